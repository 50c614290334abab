// A consumer of the installed cvrsplat package: decodes a model, draws its
// sprite sheet with the library and checks the first drawn pixel of frame 0:
// opaque, and the palette colour of the index drawn there.
#include <cstdio>

#include <cvrsplat/core/cvr_read.h>
#include <cvrsplat/sheet/sheet.h>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: consumer MODEL.cvr\n"), 2;
  auto model = cvrsplat::core::load_cvr(argv[1]);
  if (!model) return std::fprintf(stderr, "%s\n", model.error().to_string().c_str()), 1;
  cvrsplat::sheet::SheetSpec spec;
  spec.indexed = true;
  const auto scene = cvrsplat::render::Scene::of(*model);
  auto made = cvrsplat::sheet::make_sheet(scene, spec);  // Result: the limits refuse by name
  if (!made) return std::fprintf(stderr, "%s\n", made.error().to_string().c_str()), 1;
  const cvrsplat::sheet::Sheet& sheet = *made;
  const auto& c = sheet.cells.at(0);
  int x = -1, y = -1;
  for (int j = 0; j < c.h && x < 0; ++j)
    for (int i = 0; i < c.w && x < 0; ++i)
      if (sheet.coverage.at(c.x + i, c.y + j)) x = c.x + i, y = c.y + j;
  if (x < 0) return std::fprintf(stderr, "frame 0 draws nothing\n"), 1;
  const auto px = sheet.rgba.at(x, y);
  const auto rgb = sheet.palette[sheet.index.at(x, y)];
  std::printf("%dx%d sheet, %zu frames; pixel (%d,%d) = %u,%u,%u,%u\n", sheet.width, sheet.height,
              sheet.cells.size(), x, y, px.r, px.g, px.b, px.a);
  return px.a == 255 && px.r == rgb[0] && px.g == rgb[1] && px.b == rgb[2] ? 0 : 1;
}
