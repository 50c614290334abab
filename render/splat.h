// cvrsplat::render — the splat kernels: prepared view → pixels.
//
// splat_view draws every prepared object, in order, into the target's index,
// depth and (material path) X1R5G5B5 buffers: per voxel one move by the step
// of its direction code, then one plot (engine-render §3, engine-details §2),
// a pixel written only when its 16-bit depth is strictly below the stored one.
// Two implementations with the same signature and bit-identical results:
// splat_view_scalar, the reference that walks the chains exactly as the game
// does, and splat_view_simd (Highway, dynamic dispatch), which computes
// positions and shades 1 vector at a time and plots them in stream order.
// splat_view is the one place that chooses (scalar when CVRSPLAT_FORCE_SCALAR).
// Nothing here allocates. The target buffers must be canvas-sized.
#pragma once

#include <cstddef>
#include <cstdint>

#include "render/prepare.h"

namespace cvrsplat::render {

struct SplatTarget {
  uint8_t* index = nullptr;    ptrdiff_t index_stride = 0;  // elements
  uint16_t* depth = nullptr;   ptrdiff_t depth_stride = 0;
  uint16_t* rgb555 = nullptr;  ptrdiff_t rgb555_stride = 0; // only if view.want_rgb555
  int width = 0, height = 0;
};

struct ClipCounts {
  uint64_t voxels = 0;   // voxels plotted (footprints attempted)
  uint64_t clipped = 0;  // of which part or all of the footprint fell off the canvas
};

// The extremes of the 24.8 destination positions (X, Y as the walk gives
// them, before any footprint) of one object's plotted voxels; when voxels
// is 0 the extremes are meaningless. The extent pass (render.h,
// view_extent) needs only these. Scalar reference and Highway twin, chosen by
// object_bounds like splat_view.
struct PositionBounds {
  int32_t x0 = INT32_MAX, y0 = INT32_MAX, x1 = INT32_MIN, y1 = INT32_MIN;
  uint64_t voxels = 0;
  bool operator==(const PositionBounds&) const = default;
};
PositionBounds object_bounds_scalar(const PreparedView& view, const PreparedObject& object);
PositionBounds object_bounds(const PreparedView& view, const PreparedObject& object);
#if !CVRSPLAT_FORCE_SCALAR
PositionBounds object_bounds_simd(const PreparedView& view, const PreparedObject& object);
#endif

void splat_view_scalar(const PreparedView& view, const SplatTarget& target, ClipCounts& counts);
void splat_view(const PreparedView& view, const SplatTarget& target, ClipCounts& counts);
#if !CVRSPLAT_FORCE_SCALAR
void splat_view_simd(const PreparedView& view, const SplatTarget& target, ClipCounts& counts);
#endif

}  // namespace cvrsplat::render
