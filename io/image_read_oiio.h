// cvrsplat::io — reading any image format through OpenImageIO (target
// cvrsplat_io_oiio). Linked only by `cvrsplat-diff` and the tests, never by
// the cvrsplat CLI.
//
// read_image_oiio reads the first subimage of any file OpenImageIO opens
// (PNG included: the tests use it as a reader independent of our libpng
// code) as 8-bit straight-alpha RGBA: 1 channel is grey, 2 grey + alpha,
// 3 RGB, 4 or more RGBA from the first four; samples of other types are
// converted by OpenImageIO (floats clamped to 0..1 and scaled). Sides above
// 32768 are refused before pixels are read. read_image_rgba8 reads PNGs
// through libpng (io::read_rgba_png) and everything else as above.
// Nothing throws; errors name the path.
#pragma once

#include <string>

#include "core/result.h"
#include "render/image.h"

namespace cvrsplat::io {

core::Result<render::ImageRgba8> read_image_oiio(const std::string& path);
core::Result<render::ImageRgba8> read_image_rgba8(const std::string& path);

}  // namespace cvrsplat::io
