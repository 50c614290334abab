// libFuzzer target: decode, then render one view whose options (facing,
// zoom, light model, splat, colour path, fit) come from two bytes of the
// input itself, so valid .cvr seeds stay valid.
// Caps, so that one input costs well under a millisecond (the per-pixel clear
// and resolve dominate): zoom -8..6 (game cells of 50x37 to 137x103 px;
// scale and the 1x1/2x2 footprint choice still vary with the file's units
// per voxel), and a --fit canvas larger than kMaxPixels is replaced by the
// zoom's game cell (the extent pass still runs, the view is drawn clipped).
// A cover-splat view whose footprint (it grows with the file's units per
// voxel and animation matrices) is over kMaxCoverHalf px from the centre in
// x or y is drawn with the engine splat instead (real models: about 1 px).
// Models of more than 2 M voxels are not rendered.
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
  constexpr int64_t kMaxPixels = 256 * 256;
  constexpr float kMaxCoverHalf = 4;
  render::ViewSpec spec;
  spec.facing = a & 7;
  spec.zoom = int((a >> 3) & 7) * 2 - 8;     // -8 .. 6
  spec.frame = b & 3;
  spec.light_model = (b & 0x30) == 0x10 ? render::LightModel::lambert
                   : (b & 0x30) == 0x20 ? render::LightModel::flat : render::LightModel::engine;
  spec.splat = (b & 0x40) ? render::SplatMode::cover : render::SplatMode::engine;
  spec.colour = (b & 0x80) ? render::ColourPath::material : render::ColourPath::palette;
  spec.fit = (a & 0xc0) == 0xc0;
  const render::Scene scene = render::Scene::of(*m);
  render::PreparedView scratch;
  const render::Canvas fitted = render::resolve_canvas(scene, spec, scratch);
  spec.canvas = int64_t(fitted.width) * fitted.height <= kMaxPixels ? fitted : render::game_cell(spec.zoom);
  if (spec.splat == render::SplatMode::cover) {
    render::prepare_view(scene, spec, *spec.canvas, scratch);
    for (const auto& o : scratch.objects)
      if (!(o.cover_half_x <= kMaxCoverHalf && o.cover_half_y <= kMaxCoverHalf))
        spec.splat = render::SplatMode::engine;
  }
  auto frame = render::render_view(scene, spec);
  (void)frame;
  return 0;
}
