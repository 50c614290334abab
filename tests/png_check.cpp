#include "tests/png_check.h"

#include <gtest/gtest.h>

#include "io/image_read_oiio.h"

namespace cvrsplat::test {
namespace {

// Both sizes equal and every pixel equal, or one ADD_FAILURE.
void expect_same(const std::string& path, const render::ImageRgba8& ours,
                 const render::ImageRgba8& oiio) {
  if (ours.width() != oiio.width() || ours.height() != oiio.height()) {
    ADD_FAILURE() << path << ": libpng reads " << ours.width() << "x" << ours.height()
                  << ", OpenImageIO " << oiio.width() << "x" << oiio.height();
    return;
  }
  for (int y = 0; y < ours.height(); ++y)
    for (int x = 0; x < ours.width(); ++x)
      if (!(ours.at(x, y) == oiio.at(x, y))) {
        const render::Rgba8 a = ours.at(x, y), b = oiio.at(x, y);
        ADD_FAILURE() << path << " (" << x << ", " << y << "): libpng " << int(a.r) << "," << int(a.g)
                      << "," << int(a.b) << "," << int(a.a) << " vs OpenImageIO " << int(b.r) << ","
                      << int(b.g) << "," << int(b.b) << "," << int(b.a);
        return;
      }
}

core::Result<render::ImageRgba8> read_oiio_or_fail(const std::string& path) {
  auto oiio = io::read_image_oiio(path);
  if (!oiio) ADD_FAILURE() << path << ": libpng reads it, OpenImageIO does not: " << oiio.error().to_string();
  return oiio;
}

}  // namespace

core::Result<render::ImageRgba8> read_png_rgba(const std::string& path) {
  auto ours = io::read_rgba_png(path);
  if (!ours) return ours;
  if (auto oiio = read_oiio_or_fail(path)) expect_same(path, *ours, *oiio);
  return ours;
}

core::Result<io::IndexedImage> read_png_indexed(const std::string& path) {
  auto ours = io::read_indexed_png(path);
  if (!ours) return ours;
  auto oiio = read_oiio_or_fail(path);
  if (!oiio) return ours;
  render::ImageRgba8 expanded(ours->indices.width(), ours->indices.height());
  for (int y = 0; y < expanded.height(); ++y)
    for (int x = 0; x < expanded.width(); ++x) {
      const uint8_t i = ours->indices.at(x, y);
      const auto& c = ours->palette[i];
      expanded.at(x, y) = {c[0], c[1], c[2], ours->alpha[i]};
    }
  // Under alpha 0 OpenImageIO may report any colour; compare what is seen.
  for (int y = 0; y < expanded.height(); ++y)
    for (int x = 0; x < expanded.width(); ++x)
      if (expanded.at(x, y).a == 0 && oiio->at(x, y).a == 0) expanded.at(x, y) = oiio->at(x, y);
  expect_same(path, expanded, *oiio);
  return ours;
}

}  // namespace cvrsplat::test
