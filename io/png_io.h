// cvrsplat::io — PNG files in and out.
//
// RGBA images (any PNG is read, expanded to 8-bit straight-alpha RGBA) and
// indexed images, whose raw palette indices survive exactly. Reads go
// through libpng, writes through our own chunk writer and libdeflate
// (io/png_codec.h). No OpenImageIO: the CLI that writes these starts without
// its libraries. Writes are atomic (io/atomic_file.h): the target is
// replaced whole or left as it was, and errors name the path.
// level is libdeflate's: 0 stored (no compression), 1 fastest .. 12
// smallest (6 about zlib 6's size, several times faster; 10-12 are much
// slower); other values are clamped. Pixels never depend on it.
// kPngFastLevel is the batch commands' default (sheet, unit, units),
// chosen in BENCHMARKS.md "PNG (io/png_encode.cpp)": files 15 % smaller
// than zlib 1's, at about its speed; single images (render, diff -o) keep 6.
// Nothing here throws; unreadable or malformed files return an Error.
//
// RGBA images can also be stored as palette PNGs (colour type 3, PLTE +
// tRNS) that decode to the very same RGBA pixels, with a quarter of the
// bytes to compress (BENCHMARKS.md "PNG encoding"): a reader that expands
// palettes (libpng, OpenImageIO, browsers, PIL's .convert("RGBA")) gets
// every pixel unchanged.
// - encode_rgba_png_as_palette: an image of the palette colour path, known
//   by its indexed twin (drawn pixels are {palette[index], 255}, undrawn
//   {0, 0, 0, 0}): written as write_indexed_png would write the twin,
//   except that the transparent entry's colour is black. When drawn pixels
//   use all 256 indices (257 values with the background) it is RGBA.
// - encode_rgba_png_counted: any image; colour type 3 when it holds at most
//   256 distinct RGBA values (one pass that stops at the 257th), else RGBA.
//   Entries are numbered in order of first appearance, tRNS ends at the
//   last entry that is not opaque.
//
// Indexed PNGs are 8-bit with the given 256-entry PLTE and a tRNS chunk that
// makes exactly one index transparent (the background):
// - no coverage mask: index 0 is the background (transparent);
// - with a coverage mask (non-zero = drawn): undrawn pixels are written as
//   the transparent index, drawn pixels keep their own index. The
//   transparent index is 0 unless a drawn pixel has index 0 (faction tables
//   can map a voxel to 0, engine-details "The game palette"); then it is the
//   lowest index that no drawn pixel uses, so every drawn index is kept
//   exactly and the palette is unchanged. Only if drawn pixels use all 256
//   indices are drawn index-0 pixels remapped to the other entry nearest in
//   RGB (an exact RGB match when one exists) and index 0 stays transparent.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "render/image.h"

namespace cvrsplat::io {

inline constexpr int kPngFastLevel = 3;
inline constexpr int kPngMaxLevel = 12;  // the highest level (libdeflate's slowest, smallest)

using Palette = std::array<std::array<uint8_t, 3>, 256>;  // RGB, as core::Model::palette

struct IndexedImage {
  render::ImageU8 indices;                 // raw palette indices
  Palette palette{};               // PLTE, entries past the file's count are black
  std::array<uint8_t, 256> alpha;  // tRNS, 255 where the file gives none

  IndexedImage() { alpha.fill(255); }
};

core::Status write_rgba_png(const std::string& path, const render::ImageRgba8& image, int level = 6);

// The bytes write_rgba_png / write_indexed_png would write (for files that
// are committed together, io/atomic_file.h AtomicGroup). Errors carry no path.
core::Result<std::vector<uint8_t>> encode_rgba_png(const render::ImageRgba8& image, int level = 6);
core::Result<std::vector<uint8_t>> encode_indexed_png(const render::ImageU8& indices, const render::ImageU8* coverage,
                                                      const Palette& palette, int level = 6);

// The palette-path origin of an RGBA image (render/render.h resolve_frame):
// the image equals {palette[i], 255} where coverage is non-zero, {0,0,0,0}
// elsewhere. All three have the image's size (else a usage Error).
struct IndexedTwin {
  const render::ImageU8& indices;
  const render::ImageU8& coverage;
  const Palette& palette;
};
core::Result<std::vector<uint8_t>> encode_rgba_png_as_palette(const render::ImageRgba8& image,
                                                              const IndexedTwin& twin, int level = 6);
core::Result<std::vector<uint8_t>> encode_rgba_png_counted(const render::ImageRgba8& image, int level = 6);

// True when BYTES (from an encode_* above) are a palette PNG (colour type 3).
bool is_palette_png(std::span<const uint8_t> bytes);

// COVERAGE, when given, must have the size of INDICES.
core::Status write_indexed_png(const std::string& path, const render::ImageU8& indices,
                               const render::ImageU8* coverage, const Palette& palette,
                               int level = 6);

// Palette PNGs only (bit depths 1..8 are unpacked to one index per byte);
// any other colour type is an Error.
core::Result<IndexedImage> read_indexed_png(const std::string& path);

core::Result<render::ImageRgba8> read_rgba_png(const std::string& path);

// The transparent index write_indexed_png uses for INDICES under COVERAGE
// (see above), or -1 when drawn pixels use every index. Exposed for tests.
int pick_transparent_index(const render::ImageU8& indices, const render::ImageU8& coverage);

}  // namespace cvrsplat::io
