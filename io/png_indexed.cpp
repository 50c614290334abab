// Indexed PNGs (io/png_io.h, io/png_codec.h): the raw
// palette indices survive exactly in both directions.
#include <algorithm>
#include <climits>
#include <cstring>
#include <vector>

#include "io/png_codec.h"
#include "io/png_io.h"

namespace cvrsplat::io {

using render::ImageRgba8;
using render::ImageU8;

namespace {

// True when a drawn pixel has index 0. A branch-free reduction the compiler
// vectorises: the common case (index 0 unused, so it is the background)
// needs no histogram.
bool drawn_zero(const ImageU8& indices, const ImageU8& coverage) {
  for (int y = 0; y < indices.height(); ++y) {
    const uint8_t* ix = indices.row(y);
    const uint8_t* cv = coverage.row(y);
    uint8_t any = 0;
    for (int x = 0; x < indices.width(); ++x) any |= uint8_t((cv[x] != 0) & (ix[x] == 0));
    if (any) return true;
  }
  return false;
}

// What the indexed writer hands the encoder, row by row (png_io.h): raw
// indices, or under a coverage mask the background index where nothing is
// drawn and drawn index 0 as zero_to when index 0 is the background.
struct IndexedRows {
  const ImageU8* indices;
  const ImageU8* coverage;
  uint8_t transparent, zero_to;

  static void fill(const void* ctx, uint32_t y, uint8_t* dst) {
    const auto& r = *static_cast<const IndexedRows*>(ctx);
    const uint8_t* ix = r.indices->row(int(y));
    const int w = r.indices->width();
    if (!r.coverage) {
      std::memcpy(dst, ix, size_t(w));
      return;
    }
    const uint8_t* cv = r.coverage->row(int(y));
    const uint8_t t = r.transparent;
    if (r.zero_to == 0) {  // every drawn index kept: a select the compiler vectorises
      for (int x = 0; x < w; ++x) dst[x] = cv[x] ? ix[x] : t;
    } else {
      for (int x = 0; x < w; ++x) dst[x] = cv[x] ? (ix[x] == 0 ? r.zero_to : ix[x]) : t;
    }
  }
};

}  // namespace

int pick_transparent_index(const render::ImageU8& indices, const render::ImageU8& coverage) {
  if (!drawn_zero(indices, coverage)) return 0;
  bool used[257] = {};  // [256]: undrawn pixels, ignored
  for (int y = 0; y < indices.height(); ++y) {
    const uint8_t* ix = indices.row(y);
    const uint8_t* cv = coverage.row(y);
    for (int x = 0; x < indices.width(); ++x) used[cv[x] ? ix[x] : 256] = true;
  }
  for (int i = 0; i < 256; ++i)
    if (!used[i]) return i;
  return -1;
}

core::Result<std::vector<uint8_t>> encode_indexed_png(const ImageU8& indices, const ImageU8* coverage,
                                                      const Palette& palette, int level) {
  const int w = indices.width(), h = indices.height();
  if (indices.empty()) return core::make_error(core::ErrorKind::usage, "cannot write an empty image as PNG");
  if (coverage && (coverage->width() != w || coverage->height() != h))
    return core::make_error(core::ErrorKind::usage, "coverage mask size differs from the index image");

  // Background index and the remap for drawn index-0 pixels (png_io.h).
  int transparent = 0;
  uint8_t zero_to = 0;
  if (coverage) {
    transparent = pick_transparent_index(indices, *coverage);
    if (transparent < 0) {
      transparent = 0;
      int best = INT_MAX;
      for (int j = 1; j < 256; ++j) {
        int d = 0;
        for (int c = 0; c < 3; ++c) d += (palette[j][c] - palette[0][c]) * (palette[j][c] - palette[0][c]);
        if (d < best) {
          best = d;
          zero_to = static_cast<uint8_t>(j);
        }
      }
    }
  }

  return encode_index_rows(indices, coverage, palette, static_cast<uint8_t>(transparent), zero_to, level);
}

core::Result<std::vector<uint8_t>> encode_index_rows(const ImageU8& indices, const ImageU8* coverage,
                                                     const Palette& plte, uint8_t transparent, uint8_t zero_to,
                                                     int level) {
  const IndexedRows rows{&indices, coverage, transparent, zero_to};
  PngEncodeInput in;
  in.width = static_cast<uint32_t>(indices.width());
  in.height = static_cast<uint32_t>(indices.height());
  in.palette = true;
  in.fill_row = IndexedRows::fill;
  in.fill_ctx = &rows;
  in.plte = plte;
  in.trns.fill(255);
  in.trns[transparent] = 0;
  in.num_trns = transparent + 1;  // entries past tRNS are opaque
  in.level = level;
  return encode_png(in);
}

core::Result<IndexedImage> read_indexed_png(const std::string& path) {
  auto png = decode_png_file(path, PngDecodeMode::indices);
  if (!png) return png.error();
  IndexedImage out;
  out.palette = png->plte;
  out.alpha = png->trns;
  out.indices.resize(static_cast<int>(png->width), static_cast<int>(png->height));
  for (int y = 0; y < out.indices.height(); ++y)
    std::copy_n(png->pixels.data() + size_t(png->width) * size_t(y), png->width, out.indices.row(y));
  return out;
}

}  // namespace cvrsplat::io
