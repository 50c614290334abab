// The reference kernel: each chain walked exactly as the game's inner loop
// does it (render/walk.h), each voxel plotted as it is reached.
#include <algorithm>
#include <cstdint>

#include "render/splat.h"
#include "render/detail/splat_plot.h"
#include "render/detail/walk.h"

namespace cvrsplat::render {
namespace {

template <detail::Foot F>
void draw_object(const PreparedView& v, const PreparedObject& o, detail::Plotter& p) {
  auto sink = [&](int32_t X, int32_t Y, uint16_t z, unsigned key) {
    p.plot<F>(X, Y, z, o.colour_table[key], o.rgb555_table ? o.rgb555_table[key] : uint16_t(0));
  };
  detail::walk_object(v, o, sink);
}

}  // namespace

void splat_view_scalar(const PreparedView& view, const SplatTarget& target, ClipCounts& counts) {
  detail::Plotter p(target);
  for (const PreparedObject& o : view.objects) {
    counts.voxels += detail::voxels_of(view, o);
    switch (detail::foot_of(view, o)) {
      case detail::Foot::small: draw_object<detail::Foot::small>(view, o, p); break;
      case detail::Foot::block: draw_object<detail::Foot::block>(view, o, p); break;
      case detail::Foot::cover:
        p.cover_hx = detail::cover_half_fixed(o.cover_half_x);
        p.cover_hy = detail::cover_half_fixed(o.cover_half_y);
        draw_object<detail::Foot::cover>(view, o, p);
        break;
    }
  }
  counts.clipped += p.clipped;
}

PositionBounds object_bounds_scalar(const PreparedView& view, const PreparedObject& object) {
  PositionBounds r;
  auto sink = [&](int32_t X, int32_t Y, uint16_t, unsigned) {
    r.x0 = std::min(r.x0, X), r.x1 = std::max(r.x1, X);
    r.y0 = std::min(r.y0, Y), r.y1 = std::max(r.y1, Y);
  };
  detail::walk_object(view, object, sink);
  r.voxels = detail::voxels_of(view, object);
  return r;
}

// The one selection point between the kernels.
void splat_view(const PreparedView& view, const SplatTarget& target, ClipCounts& counts) {
#if CVRSPLAT_FORCE_SCALAR
  splat_view_scalar(view, target, counts);
#else
  splat_view_simd(view, target, counts);
#endif
}

PositionBounds object_bounds(const PreparedView& view, const PreparedObject& object) {
#if CVRSPLAT_FORCE_SCALAR
  return object_bounds_scalar(view, object);
#else
  return object_bounds_simd(view, object);
#endif
}

}  // namespace cvrsplat::render
