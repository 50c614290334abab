// libFuzzer target: decode, then render one view whose options (facing,
// zoom, light model, splat, colour path, fit) come from two bytes of the
// input itself, so valid .cvr seeds stay valid.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/cvr_read.h"
#include "render/render.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cvrsplat;
  if (size < 2) return 0;
  const uint8_t a = data[size - 1], b = data[size / 2];
  auto m = core::read_cvr(std::span<const uint8_t>(data, size), "fuzz");
  if (!m) return 0;
  uint64_t voxels = 0;
  for (const auto& o : m->objects)
    for (const auto& l : o.lods) voxels += l.voxels.size();
  if (voxels > 2'000'000) return 0;
  render::ViewSpec spec;
  spec.facing = a & 7;
  spec.zoom = int((a >> 3) & 7) * 8 - 8;     // -8 .. 48
  spec.frame = b & 3;
  spec.light_model = (b & 0x30) == 0x10 ? render::LightModel::lambert
                   : (b & 0x30) == 0x20 ? render::LightModel::flat : render::LightModel::engine;
  spec.splat = (b & 0x40) ? render::SplatMode::cover : render::SplatMode::engine;
  spec.colour = (b & 0x80) ? render::ColourPath::material : render::ColourPath::palette;
  spec.fit = (a & 0xc0) == 0xc0;
  auto frame = render::render_view(render::Scene::of(*m), spec);
  (void)frame;
  return 0;
}
