// cvrsplat::render — the unit's shadow, made the way the game makes it.
//
// engine-details §4: every voxel is projected along the shadow vector onto
// the ground plane z = 0, then to the screen with the view's camera and
// scale; the projection is rounded and stepped in the same 24.8 fixed point
// as the object pass (engine-details §2), with the object's own LOD, frame,
// hidden flags and 1×1/2×2 footprint, and there is no depth test: the result
// is a mask. The shadow vector is C⁻¹·L (engine-details §4, cvr-format §4.3)
// with L = ViewSpec::shadow_light, by default the game's hard-coded
// (−1, 1, 1)/√3 whatever the shading light is (engine-details §7), so the
// default shadow falls below-left of the unit.
//
// prepare_shadow fills a PreparedView whose depth is 0 everywhere: drawn by
// any splat kernel (draw_prepared), the first write to a pixel wins and every
// later one is a tie, so the coverage is exactly the game's shadow mask.
#pragma once

#include "core/model.h"
#include "render/image.h"
#include "render/prepare.h"
#include "render/render.h"
#include "render/view.h"

namespace cvrsplat::render {

// C⁻¹·L, float32, L = spec.shadow_light or the built-in (−1, 1, 1)/√3.
core::Vec3f shadow_vector(const ViewSpec& spec);

// The shadow pass of the view SPEC of SCENE on CANVAS (anchor as for the unit).
void prepare_shadow(const Scene& scene, const ViewSpec& spec, const Canvas& canvas,
                    PreparedView& out);

// Draws a prepared shadow into SCRATCH; scratch.coverage is the mask (1 = shadow).
void draw_shadow(const PreparedView& shadow, Frame& scratch);

}  // namespace cvrsplat::render
