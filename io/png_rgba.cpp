// RGBA PNGs through OpenImageIO (io/png_io.h). OIIO premultiplies alpha
// on PNG input and divides it out on output unless told the data is
// unassociated; our buffers are straight alpha, so both directions set
// "oiio:UnassociatedAlpha" — otherwise a pixel with alpha 0 would lose its
// colour and partial alpha would round twice.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "io/atomic_file.h"
#include "io/png_io.h"

namespace cvrsplat::io {
namespace {

constexpr int kMaxSide = 1 << 15;  // as for indexed PNGs: bounds memory on hostile headers

core::Error fail(const std::string& path, std::string what) { return {path, {}, 0, std::move(what)}; }

// OIIO keeps a per-thread error string; take it so the next call starts clean.
std::string oiio_error() {
  std::string e = OIIO::geterror();
  return e.empty() ? std::string("unknown OpenImageIO error") : e;
}

}  // namespace

core::Status write_rgba_png(const std::string& path, const render::ImageRgba8& image, int zlib_level) {
  if (image.empty()) return fail(path, "cannot write an empty image as PNG");
  return write_atomic(path, [&](const std::string& temp) -> core::Status {
    // Created by format name: the temporary file has no .png extension.
    auto out = OIIO::ImageOutput::create("png");
    if (!out) return fail(path, "no OpenImageIO PNG writer: " + oiio_error());
    OIIO::ImageSpec spec(image.width(), image.height(), 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("png:compressionLevel", std::clamp(zlib_level, 0, 9));
    // No row filters (PNG_FILTER_NONE = 8; OIIO's 0 means libpng's adaptive
    // choice): sprites are flat runs on a transparent field, where filtering
    // only hurts. Measured on a 3200x1725 mosaic of the engine references at
    // level 6: 211 ms / 286 KB unfiltered vs 525 ms / 441 KB adaptive.
    // libpng already leaves palette images unfiltered.
    spec.attribute("png:filter", 8);
    if (!out->open(temp, spec)) return fail(path, out->geterror());
    const OIIO::stride_t xstride = sizeof(render::Rgba8);
    const OIIO::stride_t ystride = static_cast<OIIO::stride_t>(image.stride()) * sizeof(render::Rgba8);
    if (!out->write_image(OIIO::TypeDesc::UINT8, image.data(), xstride, ystride))
      return fail(path, out->geterror());
    if (!out->close()) return fail(path, out->geterror());
    return core::Ok{};
  });
}

core::Result<render::ImageRgba8> read_rgba_png(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) return fail(path, oiio_error());
  if (std::string(in->format_name()) != "png") return fail(path, "not a PNG file");
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, n = spec.nchannels;
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide || spec.depth != 1)
    return fail(path, "unsupported image size " + std::to_string(w) + "x" + std::to_string(h));
  if (n < 1 || n > 4) return fail(path, "unsupported channel count " + std::to_string(n));
  std::vector<uint8_t> buf(static_cast<size_t>(w) * h * n);
  if (!in->read_image(0, 0, 0, n, OIIO::TypeDesc::UINT8, buf.data()))
    return fail(path, in->geterror());
  in->close();

  // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA (PNG's channel layouts; OIIO has
  // already expanded palettes and tRNS).
  render::ImageRgba8 img(w, h);
  for (int y = 0; y < h; ++y) {
    const uint8_t* s = buf.data() + static_cast<size_t>(y) * w * n;
    render::Rgba8* d = img.row(y);
    for (int x = 0; x < w; ++x, s += n) {
      if (n <= 2)
        d[x] = {s[0], s[0], s[0], n == 2 ? s[1] : uint8_t{255}};
      else
        d[x] = {s[0], s[1], s[2], n == 4 ? s[3] : uint8_t{255}};
    }
  }
  return img;
}

}  // namespace cvrsplat::io
