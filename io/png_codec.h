// cvrsplat::io — PNG bytes in memory (private to the PNG readers and
// writers, io/png_io.h).
//
// encode_png (io/png_encode.cpp) turns rows of 8-bit RGBA or palette indices
// into the bytes of a PNG file: its own chunk writer, rows unfiltered, the
// IDAT stream compressed whole by libdeflate at `level` (0 stored, 1
// fastest .. 12 smallest; the same level and input always give the same
// bytes). decode_png (io/png_codec.cpp, libpng) parses PNG bytes either
// keeping palette indices (palette files only) or expanding any colour type,
// bit depth and tRNS to 8-bit straight-alpha RGBA (16-bit samples scaled
// with rounding, no gamma applied), with libpng's message on error; no
// libpng longjmp crosses a C++ frame with a destructor. Nothing throws.
// Sides above kPngMaxSide are refused before any pixel memory is allocated.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "io/png_io.h"  // kPngMaxLevel

namespace cvrsplat::io {

inline constexpr uint32_t kPngMaxSide = 1u << 15;  // 32768: a sheet is far smaller; caps memory
inline constexpr size_t kPngMaxChunk = 0x7fffffff;   // a chunk's length field is 31 bits (PNG 5.3)

// A growable byte buffer that is never zero-filled (its user writes it
// whole before reading it), kept per thread so that a job writing thousands
// of sheets does not fault in fresh pages for each one; trim() releases a
// buffer above kKeepBytes after use. get() returns null when out of memory.
struct PngScratch {
  static constexpr size_t kKeepBytes = size_t(64) << 20;
  std::unique_ptr<uint8_t[]> data;
  size_t capacity = 0;

  uint8_t* get(size_t n) {
    if (n > capacity) {
      data.reset();
      capacity = 0;
      data.reset(new (std::nothrow) uint8_t[n]);
      if (!data) return nullptr;
      capacity = n;
    }
    return data.get();
  }
  void trim() {
    if (capacity > kKeepBytes) {
      data.reset();
      capacity = 0;
    }
  }
};

struct PngEncodeInput {
  uint32_t width = 0, height = 0;
  bool palette = false;                 // false: 4 bytes per pixel RGBA
  // Writes row Y's width * (1 or 4) bytes at DST, straight into the
  // encoder's buffer (the indexed writer's coverage pass happens there).
  void (*fill_row)(const void* ctx, uint32_t y, uint8_t* dst) = nullptr;
  const void* fill_ctx = nullptr;
  std::array<std::array<uint8_t, 3>, 256> plte{};  // palette only: the first num_plte entries written
  int num_plte = 256;                    // palette only: 1..256, above every index of the rows
  std::array<uint8_t, 256> trns{};       // palette only: alpha of the first num_trns entries
  int num_trns = 0;
  int level = 6;                         // libdeflate 0..kPngMaxLevel, clamped
  size_t idat_max = kPngMaxChunk;        // largest IDAT chunk (a test lowers it to cover the split)
};

core::Result<std::vector<uint8_t>> encode_png(const PngEncodeInput& in);

// A palette PNG of INDICES (io/png_indexed.cpp): under COVERAGE (may be
// null) undrawn pixels are written as TRANSPARENT and drawn index 0 as
// ZERO_TO (0: kept); PLTE is PLTE, tRNS makes TRANSPARENT alone transparent
// (entries past it are opaque and left out). The indexed writer and the
// palette form of the palette path's RGBA images share it.
core::Result<std::vector<uint8_t>> encode_index_rows(const render::ImageU8& indices, const render::ImageU8* coverage,
                                                     const Palette& plte, uint8_t transparent, uint8_t zero_to,
                                                     int level);

struct PngDecoded {
  uint32_t width = 0, height = 0;
  int channels = 0;               // 1: palette indices, 4: RGBA
  std::vector<uint8_t> pixels;    // width * channels bytes per row, rows packed
  std::array<std::array<uint8_t, 3>, 256> plte{};  // indices only; missing entries black
  std::array<uint8_t, 256> trns{};                  // indices only; 255 where the file gives none
};

enum class PngDecodeMode { indices, rgba };

// WHAT names the input in errors (a path).
core::Result<PngDecoded> decode_png(std::span<const uint8_t> bytes, PngDecodeMode mode,
                                    const std::string& what);

// decode_png of the whole file at PATH (errors name it).
core::Result<PngDecoded> decode_png_file(const std::string& path, PngDecodeMode mode);

// True when BYTES start with the 8-byte PNG signature.
bool has_png_signature(std::span<const uint8_t> bytes);

// What the first bytes of the file at PATH say: unreadable (missing, not a
// regular file, or no permission), a PNG, or something else.
enum class FileKind { unreadable, png, other };
FileKind sniff_png_file(const std::string& path);

}  // namespace cvrsplat::io
