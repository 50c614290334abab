// RGBA images written as palette PNGs (io/png_io.h): every decoded RGBA
// pixel equals the image's, the rows hold one byte a pixel instead of four.
// On the sparse sheets that is most of the encoder's time: libdeflate
// hashes every byte of the transparent field (bench/NOTES.md "PNG").
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "io/png_codec.h"
#include "io/png_io.h"

namespace cvrsplat::io {

using render::ImageRgba8;
using render::ImageU8;
using render::Rgba8;

namespace {

bool same_size(const ImageRgba8& a, const ImageU8& b) { return a.width() == b.width() && a.height() == b.height(); }

// Distinct RGBA values by open addressing: at most 256 entries in 1024
// slots, so a probe sequence stays short; the slot's value is entry + 1
// (0: empty), since every 32-bit key is a colour.
class ColourTable {
 public:
  // The entry of KEY, added when new; -1 once a 257th value appears.
  int find_or_add(uint32_t key) {
    for (uint32_t s = (key * 0x9E3779B1u) >> 22;; s = (s + 1) & 1023) {
      if (slot_[s] == 0) {
        if (n_ == 256) return -1;
        keys_[s] = key;
        colours_[n_] = key;
        slot_[s] = uint16_t(++n_);
        return n_ - 1;
      }
      if (keys_[s] == key) return slot_[s] - 1;
    }
  }
  int size() const { return n_; }
  uint32_t colour(int i) const { return colours_[i]; }

 private:
  uint32_t keys_[1024];
  uint16_t slot_[1024] = {};
  uint32_t colours_[256];
  int n_ = 0;
};

uint32_t load(const Rgba8& p) {
  uint32_t v;
  std::memcpy(&v, &p, 4);
  return v;
}

// The counted palette's rows: indices packed width × height.
struct PackedRows {
  const uint8_t* data;
  size_t width;
  static void fill(const void* ctx, uint32_t y, uint8_t* dst) {
    const auto& r = *static_cast<const PackedRows*>(ctx);
    std::memcpy(dst, r.data + r.width * y, r.width);
  }
};

}  // namespace

core::Result<std::vector<uint8_t>> encode_rgba_png_as_palette(const ImageRgba8& image, const IndexedTwin& twin,
                                                              int level) {
  if (image.empty()) return core::make_error(core::ErrorKind::usage, "cannot write an empty image as PNG");
  if (!same_size(image, twin.indices) || !same_size(image, twin.coverage))
    return core::make_error(core::ErrorKind::usage, "the indexed twin's size differs from the RGBA image");
  // Undrawn pixels take an index no drawn pixel uses (0 unless one does,
  // png_io.h); its entry is made black so that they decode to {0,0,0,0}
  // as in the image. Without a free index the values are 257: RGBA.
  const int transparent = pick_transparent_index(twin.indices, twin.coverage);
  if (transparent < 0) return encode_rgba_png(image, level);
  Palette plte = twin.palette;
  plte[transparent] = {0, 0, 0};
  return encode_index_rows(twin.indices, &twin.coverage, plte, uint8_t(transparent), 0, level);
}

core::Result<std::vector<uint8_t>> encode_rgba_png_counted(const ImageRgba8& image, int level) {
  if (image.empty()) return core::make_error(core::ErrorKind::usage, "cannot write an empty image as PNG");
  const size_t w = size_t(image.width()), h = size_t(image.height());
  thread_local PngScratch scratch;
  struct Trim {  // releases an oversized buffer on every return
    ~Trim() { scratch.trim(); }
  } trim;
  uint8_t* packed = scratch.get(w * h);
  if (!packed) return encode_rgba_png(image, level);  // the RGBA writer needs no extra buffer
  auto table = std::make_unique<ColourTable>();
  // A lookup only where the colour changes: sheets are long runs (the
  // transparent field, flat sprite spans), so most pixels cost a compare.
  uint32_t prev = load(image.row(0)[0]);
  int entry = table->find_or_add(prev);
  for (size_t y = 0; y < h; ++y) {
    const Rgba8* px = image.row(int(y));
    uint8_t* out = packed + w * y;
    for (size_t x = 0; x < w; ++x) {
      const uint32_t v = load(px[x]);
      if (v != prev) {
        entry = table->find_or_add(v);
        if (entry < 0) return encode_rgba_png(image, level);
        prev = v;
      }
      out[x] = uint8_t(entry);
    }
  }
  const PackedRows rows{packed, w};
  PngEncodeInput in;
  in.width = uint32_t(w);
  in.height = uint32_t(h);
  in.palette = true;
  in.fill_row = PackedRows::fill;
  in.fill_ctx = &rows;
  in.num_plte = table->size();
  in.trns.fill(255);
  for (int i = 0; i < table->size(); ++i) {
    uint8_t c[4];  // r, g, b, a: the image's byte order (load)
    const uint32_t v = table->colour(i);
    std::memcpy(c, &v, 4);
    in.plte[i] = {c[0], c[1], c[2]};
    in.trns[i] = c[3];
    if (c[3] != 255) in.num_trns = i + 1;  // opaque entries after the last translucent one need no tRNS
  }
  in.level = level;
  return encode_png(in);
}

}  // namespace cvrsplat::io
