// Writing PNG files (io/png_io.h): encoded in memory (io/png_rgba.cpp,
// io/png_indexed.cpp), then written atomically and durably
// (io/atomic_file.h), so every write, fsync and close is checked and a
// failure leaves the previous file as it was.
#include "io/atomic_file.h"
#include "io/png_io.h"

namespace cvrsplat::io {

using render::ImageRgba8;
using render::ImageU8;
namespace {

core::Status write_encoded(const std::string& path, core::Result<std::vector<uint8_t>> bytes) {
  if (!bytes) {
    bytes.error().file = path;
    return bytes.error();
  }
  return write_file_atomic(path, *bytes);
}

}  // namespace

core::Status write_rgba_png(const std::string& path, const ImageRgba8& image, int level) {
  return write_encoded(path, encode_rgba_png(image, level));
}

core::Status write_indexed_png(const std::string& path, const ImageU8& indices,
                               const ImageU8* coverage, const Palette& palette, int level) {
  return write_encoded(path, encode_indexed_png(indices, coverage, palette, level));
}

}  // namespace cvrsplat::io
