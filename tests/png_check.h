// PNG reads for the tests, each checked against OpenImageIO: our libpng
// reader (io/png_io.h) is never the only judge of a PNG the project
// wrote. Every pixel our reader returns must equal what OpenImageIO reads
// from the same file (indexed files: palette colour and tRNS alpha of each
// index); a mismatch is a test failure (ADD_FAILURE) naming the file and
// the first differing pixel. The result is our reader's.
#pragma once

#include <string>

#include "core/result.h"
#include "io/png_io.h"

namespace cvrsplat::test {

core::Result<render::ImageRgba8> read_png_rgba(const std::string& path);
core::Result<io::IndexedImage> read_png_indexed(const std::string& path);

}  // namespace cvrsplat::test
