#include "units/unit_scene.h"

#include <algorithm>
#include <climits>
#include <cstdint>

namespace cvrsplat::units {
namespace {

bool follows_counter(const UnitPart& p) {
  return p.frame_rule == FrameRule::kCounter || p.frame_rule == FrameRule::kCounterMod15;
}

render::Scene scene_of(const std::vector<ResolvedPart>& parts, const render::PaletteRgb& palette, bool animate) {
  render::Scene s;
  s.palette = &palette;
  for (const auto& p : parts)
    s.parts.push_back(
        render::ScenePart{p.model.get(), nullptr, p.part.offset, animate && follows_counter(p.part) ? -1 : p.frame, p.table});
  return s;
}

int counter_frames(const std::vector<ResolvedPart>& parts) {
  int n = 1;
  for (const auto& p : parts) {
    if (p.part.frame_rule == FrameRule::kCounterMod15) return 15;
    // FRAME_COUNTER is a uint32: held to INT_MAX here, the sheet's frame limit refuses it by name.
    if (p.part.frame_rule == FrameRule::kCounter)
      n = static_cast<int>(std::max<int64_t>(n, std::min<int64_t>(p.model->frames, INT_MAX)));
  }
  return n;
}

}  // namespace

core::Result<UnitScene> unit_scene(const UnitData& data, const Unit& unit, ModelCache& cache, bool animate) {
  UnitScene out;
  CVRSPLAT_TRY(parts, resolve_parts(data, unit, unit.parts, cache));
  out.parts = std::move(parts);
  out.scene = scene_of(out.parts, data.palette.rgb, animate);
  out.counter_frames = animate ? counter_frames(out.parts) : 1;
  if (!unit.overlay.empty()) {
    CVRSPLAT_TRY(ov, resolve_parts(data, unit, unit.overlay, cache));
    out.overlay_parts = std::move(ov);
    out.overlay = scene_of(out.overlay_parts, data.palette.rgb, animate);
  }
  return out;
}

void compose_sheath(render::Frame& unit, const render::Frame& overlay, const render::ColourTable& sheath) {
  const int w = std::min(unit.index.width(), overlay.index.width());
  const int h = std::min(unit.index.height(), overlay.index.height());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!overlay.coverage.at(x, y) || !unit.coverage.at(x, y)) continue;
      const int level = overlay.index.at(x, y) < core::kLevels ? overlay.index.at(x, y) : core::kLevels - 1;
      uint8_t& d = unit.index.at(x, y);
      d = sheath[static_cast<size_t>(level * core::kColours + d)];
    }
}

}  // namespace cvrsplat::units
