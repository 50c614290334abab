// cvrsplat::units — a built unit as a render::Scene, and the Probability
// Sheath overlay composed onto a rendered frame.
//
// unit_scene resolves the unit's parts (unit_assets.h) and lists them as
// ScenePart {model, offset, frame, colour table} in add order, with the game
// palette as the scene palette; draw it with unit.view(zoom). The scene
// points into the UnitScene's models and into DATA's colour tables: both
// must outlive it. An armour-5 unit also gets `overlay`, the second pass.
//
// With ANIMATE, the parts whose frame follows the counter (FrameRule kCounter,
// kCounterMod15) get ScenePart frame -1, so view frame f draws counter f, and
// counter_frames is the number of counters that stays exact: 15 when a
// cnt % 15 part is present (f % frames = (f % 15) % frames only for f < 15),
// else the largest frame count of the kCounter parts (1 when none).
// The natives' 30 + cnt % 5 stays at the unit's counter.
//
// compose_sheath applies that pass (engine-details §3.4): where the overlay
// drew level L over a drawn pixel of the unit, the index d becomes
// sheath[L][d]. INFERRED: the overlay is drawn with its own depth buffer and
// changes only pixels the unit drew (a sprite has no background to tint).
// It updates the index buffer only; RGBA must be derived from it afterwards.
#pragma once

#include <vector>

#include "core/result.h"
#include "render/render.h"
#include "units/unit_assets.h"
#include "render/view.h"

namespace cvrsplat::units {

struct UnitScene {
  std::vector<ResolvedPart> parts, overlay_parts;
  render::Scene scene;
  render::Scene overlay;  // empty unless the unit has the Probability Sheath
  int counter_frames = 1;
};

core::Result<UnitScene> unit_scene(const UnitData& data, const Unit& unit, ModelCache& cache,
                                   bool animate = false);

void compose_sheath(render::Frame& unit, const render::Frame& overlay, const render::ColourTable& sheath);

}  // namespace cvrsplat::units
