// Encoding PNG bytes (io/png_codec.h) without libpng: the chunks are
// written here (PNG 1.2 / ISO 15948 section 5: length, type, data, CRC-32 of
// type and data) and the whole IDAT stream is compressed at once by
// libdeflate, which at zlib 6's size is 2-3x faster than zlib on our
// sheets (BENCHMARKS.md "PNG encoding" and "PNG (io/png_encode.cpp)").
// Every row is written with filter type 0 (none), as the libpng writer
// before it did: sprites are flat runs on a transparent field, where the
// predictors only hurt (measured there: Sub and Up add 45-70 % of bytes).
#include <libdeflate.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <new>

#include "io/png_codec.h"

namespace cvrsplat::io {
namespace {

// make_error with the "PNG encode: " prefix (the context this thin wrapper adds).
core::Error encode_error(core::ErrorKind kind, std::string message) {
  return core::make_error(kind, "PNG encode: " + std::move(message));
}

struct CompressorDeleter {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// The thread's compressor for LEVEL (libdeflate's are not thread-safe and
// cost ~0.1-1 MB each, so one per thread, replaced when the level changes).
libdeflate_compressor* compressor_for(int level) {
  thread_local std::unique_ptr<libdeflate_compressor, CompressorDeleter> c;
  thread_local int c_level = -1;
  if (!c || c_level != level) {
    c.reset(libdeflate_alloc_compressor(level));
    c_level = c ? level : -1;
  }
  return c.get();
}

void put32(uint8_t* p, uint32_t v) {
  p[0] = uint8_t(v >> 24);
  p[1] = uint8_t(v >> 16);
  p[2] = uint8_t(v >> 8);
  p[3] = uint8_t(v);
}

// Appends one chunk: big-endian length, the 4-letter type, DATA, and the
// CRC-32 of type and data.
void put_chunk(std::vector<uint8_t>& out, const char* type, const uint8_t* data, size_t n) {
  const size_t at = out.size();
  out.resize(at + 12 + n);
  uint8_t* p = out.data() + at;
  put32(p, uint32_t(n));
  std::memcpy(p + 4, type, 4);
  if (n) std::memcpy(p + 8, data, n);
  put32(p + 8 + n, libdeflate_crc32(0, p + 4, n + 4));
}

}  // namespace

core::Result<std::vector<uint8_t>> encode_png(const PngEncodeInput& in) {
  if (!in.fill_row) return encode_error(core::ErrorKind::usage, "no pixels given");
  if (in.width == 0 || in.height == 0 || in.width > kPngMaxSide || in.height > kPngMaxSide)
    return encode_error(core::ErrorKind::limit,
                        "the image is " + std::to_string(in.width) + "x" + std::to_string(in.height) +
                            " px; PNG sides here are 1.." + std::to_string(kPngMaxSide));
  const size_t bpp = in.palette ? 1 : 4;
  const size_t row_bytes = size_t(in.width) * bpp;
  const size_t raw_bytes = (row_bytes + 1) * in.height;  // at most (2^17 + 1) * 2^15: fits size_t
  const int level = std::clamp(in.level, 0, kPngMaxLevel);
  const size_t idat_max = std::clamp<size_t>(in.idat_max, 1, kPngMaxChunk);

  thread_local PngScratch filtered, packed;
  struct Trim {  // releases oversized scratch on every return
    ~Trim() {
      filtered.trim();
      packed.trim();
    }
  } trim;

  // Filter type 0 then the row's bytes, rows top to bottom (section 9).
  uint8_t* raw = filtered.get(raw_bytes);
  if (!raw)
    return encode_error(core::ErrorKind::limit,
                        "out of memory for " + std::to_string(raw_bytes) + " bytes of rows");
  for (uint32_t y = 0; y < in.height; ++y) {
    uint8_t* dst = raw + (row_bytes + 1) * y;
    dst[0] = 0;
    in.fill_row(in.fill_ctx, y, dst + 1);
  }

  libdeflate_compressor* c = compressor_for(level);
  if (!c)
    return encode_error(core::ErrorKind::io, "cannot create a compressor at level " + std::to_string(level));
  const size_t bound = libdeflate_zlib_compress_bound(c, raw_bytes);
  uint8_t* z = packed.get(bound);
  if (!z)
    return encode_error(core::ErrorKind::limit,
                        "out of memory for " + std::to_string(bound) + " compressed bytes");
  const size_t z_bytes = libdeflate_zlib_compress(c, raw, raw_bytes, z, bound);
  if (z_bytes == 0)
    return encode_error(core::ErrorKind::io,
                        "the compressor overflowed its own bound");  // never, by its contract

  const size_t idats = (z_bytes + idat_max - 1) / idat_max;
  std::vector<uint8_t> out{137, 80, 78, 71, 13, 10, 26, 10};  // the signature (section 5.2)
  out.reserve(8 + 25 + (12 + 768) + (12 + 256) + z_bytes + 12 * idats + 12);
  uint8_t ihdr[13];
  put32(ihdr, in.width);
  put32(ihdr + 4, in.height);
  ihdr[8] = 8;                       // bit depth
  ihdr[9] = in.palette ? 3 : 6;      // colour type: palette, or RGBA
  ihdr[10] = ihdr[11] = ihdr[12] = 0;  // deflate, adaptive filtering (method 0), no interlace
  put_chunk(out, "IHDR", ihdr, sizeof ihdr);
  if (in.palette) {
    uint8_t plte[256 * 3];
    const int entries = std::clamp(in.num_plte, 1, 256);
    for (int i = 0; i < entries; ++i) std::memcpy(plte + 3 * i, in.plte[i].data(), 3);
    put_chunk(out, "PLTE", plte, size_t(entries) * 3);
    const int n = std::clamp(in.num_trns, 0, entries);  // tRNS may not be longer than PLTE (11.3.2.1)
    if (n > 0) put_chunk(out, "tRNS", in.trns.data(), size_t(n));
  }
  for (size_t at = 0; at < z_bytes; at += idat_max)
    put_chunk(out, "IDAT", z + at, std::min(idat_max, z_bytes - at));
  put_chunk(out, "IEND", nullptr, 0);
  return out;
}

bool is_palette_png(std::span<const uint8_t> bytes) {
  // Signature (8), IHDR length and type (8), width, height, bit depth, then
  // the colour type (11.2.2: 3 palette, 6 RGBA).
  return has_png_signature(bytes) && bytes.size() > 25 && bytes[25] == 3;
}

}  // namespace cvrsplat::io
