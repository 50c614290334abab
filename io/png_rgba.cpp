// RGBA PNGs (io/png_io.h, io/png_codec.h). Our buffers
// are straight alpha and so is PNG, so pixels pass through unchanged in both
// directions: a pixel with alpha 0 keeps its colour.
#include <cstring>
#include <vector>

#include "io/png_codec.h"
#include "io/png_io.h"

namespace cvrsplat::io {

using render::ImageRgba8;
using render::ImageU8;

core::Result<std::vector<uint8_t>> encode_rgba_png(const ImageRgba8& image, int level) {
  if (image.empty()) return core::make_error(core::ErrorKind::usage, "cannot write an empty image as PNG");
  PngEncodeInput in;
  in.width = static_cast<uint32_t>(image.width());
  in.height = static_cast<uint32_t>(image.height());
  in.fill_row = [](const void* ctx, uint32_t y, uint8_t* dst) {
    const auto& img = *static_cast<const ImageRgba8*>(ctx);
    std::memcpy(dst, img.row(int(y)), size_t(img.width()) * 4);
  };
  in.fill_ctx = &image;
  in.level = level;
  return encode_png(in);
}

core::Result<ImageRgba8> read_rgba_png(const std::string& path) {
  auto png = decode_png_file(path, PngDecodeMode::rgba);
  if (!png) return png.error();
  ImageRgba8 img(static_cast<int>(png->width), static_cast<int>(png->height));
  const size_t row_bytes = size_t(png->width) * 4;
  for (int y = 0; y < img.height(); ++y)
    std::memcpy(img.row(y), png->pixels.data() + row_bytes * size_t(y), row_bytes);
  return img;
}

}  // namespace cvrsplat::io
