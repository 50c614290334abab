// Indexed PNGs through libpng (io/png_io.h, io/png_codec.h): the raw
// palette indices survive exactly in both directions.
#include <algorithm>
#include <climits>
#include <vector>

#include "io/png_codec.h"
#include "io/png_io.h"

namespace cvrsplat::io {

using render::ImageRgba8;
using render::ImageU8;

int pick_transparent_index(const render::ImageU8& indices, const render::ImageU8& coverage) {
  bool used[256] = {};
  for (int y = 0; y < indices.height(); ++y) {
    const uint8_t* ix = indices.row(y);
    const uint8_t* cv = coverage.row(y);
    for (int x = 0; x < indices.width(); ++x)
      if (cv[x]) used[ix[x]] = true;
  }
  for (int i = 0; i < 256; ++i)
    if (!used[i]) return i;
  return -1;
}

core::Result<std::vector<uint8_t>> encode_indexed_png(const ImageU8& indices, const ImageU8* coverage,
                                                      const Palette& palette, int zlib_level) {
  const int w = indices.width(), h = indices.height();
  if (indices.empty()) return core::Error{{}, {}, 0, "cannot write an empty image as PNG"};
  if (coverage && (coverage->width() != w || coverage->height() != h))
    return core::Error{{}, {}, 0, "coverage mask size differs from the index image"};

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

  std::vector<uint8_t> pixels;
  std::vector<const uint8_t*> rows(static_cast<size_t>(h));
  if (coverage) {
    pixels.resize(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
      const uint8_t* ix = indices.row(y);
      const uint8_t* cv = coverage->row(y);
      uint8_t* dst = pixels.data() + static_cast<size_t>(y) * w;
      for (int x = 0; x < w; ++x)
        dst[x] = !cv[x] ? static_cast<uint8_t>(transparent)
                        : (ix[x] == 0 && transparent == 0 ? zero_to : ix[x]);
      rows[y] = dst;
    }
  } else {
    for (int y = 0; y < h; ++y) rows[y] = indices.row(y);
  }

  PngEncodeInput in;
  in.width = static_cast<uint32_t>(w);
  in.height = static_cast<uint32_t>(h);
  in.palette = true;
  in.rows = rows.data();
  in.plte = palette;
  in.trns.fill(255);
  in.trns[transparent] = 0;
  in.num_trns = transparent + 1;  // entries past tRNS are opaque
  in.level = zlib_level;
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
