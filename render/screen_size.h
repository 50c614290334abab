// cvrsplat::render — how big a model is drawn at zoom 0, and the scale that
// makes an imported model game-sized.
//
// screen_size is the pixel box of frame 0 at zoom 0 over all 8 facings (the
// union of view_extent, anchor-relative, as a sheet cell for one frame is
// sized): 45×26 px for the game's VB chassis (VB.cvr), 45×27 for VBp.
// fit_scale multiplies every LOD block's units per voxel by one factor k and
// finds by bisection the largest k whose screen size fits the target box
// (width ≤ W and height ≤ H); for a longest side of PX the box is PX×PX.
// The voxels do not move: scene size = upp × voxels, and px = 0.07 px per
// scene unit at zoom 0 (cvr-format §4.5). Error if no scale in 2^±20 of the
// model's own makes it fit, or the model draws nothing.
#pragma once

#include "core/model.h"
#include "core/result.h"
#include "render/render.h"

namespace cvrsplat::render {

struct ScreenSize {
  int width = 0, height = 0;
};

// The game's VB chassis at zoom 0 (VB.cvr, measured by screen_size): the default import size.
inline constexpr ScreenSize kChassisSize{45, 26};

ScreenSize screen_size(const core::Model& model);

// Scales MODEL in place; returns its new screen size.
core::Result<ScreenSize> fit_scale(core::Model& model, ScreenSize target);

}  // namespace cvrsplat::render
