// Any image through OpenImageIO (io/image_read_oiio.h). OIIO premultiplies
// alpha on input unless told the data is unassociated; our buffers are
// straight alpha, so the read sets "oiio:UnassociatedAlpha" — otherwise a
// pixel with alpha 0 would lose its colour and partial alpha would round
// twice.
#include "io/image_read_oiio.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#include "io/png_codec.h"
#include "io/png_io.h"

namespace cvrsplat::io {
namespace {

constexpr int kMaxSide = 1 << 15;  // as for PNGs (io/png_codec.h): bounds memory on hostile headers

// OIIO keeps a per-thread error string; take it so the next call starts clean.
std::string oiio_error() {
  std::string e = OIIO::geterror();
  return e.empty() ? std::string("unknown OpenImageIO error") : e;
}

}  // namespace

core::Result<render::ImageRgba8> read_image_oiio(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    // OIIO's message does not say why; a path that is not there is not_found.
    std::error_code ec;
    const bool there = std::filesystem::exists(path, ec);
    return core::make_error(there ? core::ErrorKind::format : core::ErrorKind::not_found, path, oiio_error());
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, n = spec.nchannels;
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide || spec.depth != 1)
    return core::make_error(w > kMaxSide || h > kMaxSide ? core::ErrorKind::limit : core::ErrorKind::format,
                            path, "unsupported image size " + std::to_string(w) + "x" + std::to_string(h));
  if (n < 1) return core::make_error(core::ErrorKind::format, path, "image without channels");
  const int used = n > 4 ? 4 : n;
  std::vector<uint8_t> buf(static_cast<size_t>(w) * h * used);
  if (!in->read_image(0, 0, 0, used, OIIO::TypeDesc::UINT8, buf.data()))
    return core::make_error(core::ErrorKind::format, path, in->geterror());
  in->close();

  render::ImageRgba8 img(w, h);
  for (int y = 0; y < h; ++y) {
    const uint8_t* s = buf.data() + static_cast<size_t>(y) * w * used;
    render::Rgba8* d = img.row(y);
    for (int x = 0; x < w; ++x, s += used) {
      if (used <= 2)
        d[x] = {s[0], s[0], s[0], used == 2 ? s[1] : uint8_t{255}};
      else
        d[x] = {s[0], s[1], s[2], used == 4 ? s[3] : uint8_t{255}};
    }
  }
  return img;
}

core::Result<render::ImageRgba8> read_image_rgba8(const std::string& path) {
  if (sniff_png_file(path) == FileKind::png) return io::read_rgba_png(path);
  return read_image_oiio(path);
}

}  // namespace cvrsplat::io
