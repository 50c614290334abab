#include "render/extent_bound.h"

#include <algorithm>
#include <limits>

#include "render/detail/splat_plot.h"
#include "render/prepare_cache.h"

namespace cvrsplat::render {

LodBoxes::Box LodBoxes::of(const core::LodBlock& lod) {
  const core::Voxels& v = lod.voxels;
  Box b{};
  const int16_t* axes[3] = {v.x.data(), v.y.data(), v.z.data()};
  for (int a = 0; a < 3; ++a) {
    // int16 accumulators in a plain loop: the compiler vectorises it
    // (a unit sheet takes the boxes of every LOD of its parts).
    int16_t lo = INT16_MAX, hi = INT16_MIN;
    const int16_t* p = axes[a];
    for (size_t i = 0; i < v.size(); ++i) {
      lo = std::min(lo, p[i]);
      hi = std::max(hi, p[i]);
    }
    b.lo[a] = lo;
    b.hi[a] = hi;
  }
  return b;
}

LodBoxes::LodBoxes(const Scene& scene, const ViewSpec* spec, PrepareCache* cache) {
  const float scale = spec ? view_scale(*spec) : 0;
  for (const ScenePart& part : scene.parts) {
    if (!part.model) continue;
    for (const core::Object& o : part.model->objects)
      for (size_t li = 0; li < o.lods.size(); ++li) {
        if (spec && int(li) != choose_lod(o, scale, spec->lod)) continue;
        const core::LodBlock& lod = o.lods[li];
        if (lod.voxels.size() == 0 || boxes_.count(&lod)) continue;
        boxes_.emplace(&lod, cache ? cache->lod_box(lod) : of(lod));
      }
  }
}

const LodBoxes::Box* LodBoxes::find(const core::LodBlock* lod) const {
  const auto it = boxes_.find(lod);
  return it == boxes_.end() ? nullptr : &it->second;
}

namespace {

struct Range {
  int64_t lo, hi;
};

// start + row·(v − s) over v in the box, in 64 bits (exact for any input).
Range linear_range(int64_t start, const int32_t* row, const int16_t* s, const LodBoxes::Box& b) {
  Range r{start, start};
  for (int a = 0; a < 3; ++a) {
    const int64_t p = int64_t(row[a]) * (int64_t(b.lo[a]) - s[a]);
    const int64_t q = int64_t(row[a]) * (int64_t(b.hi[a]) - s[a]);
    r.lo += std::min(p, q);
    r.hi += std::max(p, q);
  }
  return r;
}

bool within_int32(const Range& r) {
  return r.lo >= std::numeric_limits<int32_t>::min() && r.hi <= std::numeric_limits<int32_t>::max();
}

}  // namespace

std::optional<PixelBox> object_extent_bound(const PreparedView& view, const PreparedObject& o,
                                          const LodBoxes& boxes) {
  const int64_t ox = int64_t(view.origin_x) * 256, oy = int64_t(view.origin_y) * 256;
  if (detail::voxels_of(view, o) == 0) return PixelBox{};
  const LodBoxes::Box* b = boxes.find(o.lod);
  if (!b) return std::nullopt;
  Range x{INT64_MAX, INT64_MIN}, y{INT64_MAX, INT64_MIN};
  for (uint32_t c = 0; c < o.chain_count; ++c) {
    const ChainStart& cs = view.chains[o.first_chain + c];
    if (cs.count == 0) continue;
    const Range cx = linear_range(int64_t(cs.x) + ox, o.mr + 0, cs.pos, *b);
    const Range cy = linear_range(int64_t(cs.y) + oy, o.mr + 3, cs.pos, *b);
    // The depth accumulator is 16.16 with Mr_z·Δ shifted by 8 (prepare.h):
    // it must stay in [0, 0xFFFF·2^16) so that no depth wraps or equals the
    // background, which would leave a voxel undrawn.
    Range z = linear_range(0, o.mr + 6, cs.pos, *b);
    z = {int64_t(cs.z) + z.lo * 256, int64_t(cs.z) + z.hi * 256};
    if (!within_int32(cx) || !within_int32(cy) || z.lo < 0 || z.hi >= (int64_t(0xFFFF) << 16))
      return std::nullopt;
    x = {std::min(x.lo, cx.lo), std::max(x.hi, cx.hi)};
    y = {std::min(y.lo, cy.lo), std::max(y.hi, cy.hi)};
  }
  // The footprints as view_extent takes them; a side at the clamp may have
  // been cut, so such a bound is not used.
  const PixelBox fb = footprint_box(view, o, x.lo, y.lo, x.hi, y.hi);
  if (std::min(fb.x0, fb.y0) <= -kMaxExtent || std::max(fb.x1, fb.y1) >= kMaxExtent) return std::nullopt;
  return fb;
}

std::optional<PixelBox> extent_bound(const PreparedView& view, const LodBoxes& boxes) {
  PixelBox box;
  for (const PreparedObject& o : view.objects) {
    const auto b = object_extent_bound(view, o, boxes);
    if (!b) return std::nullopt;
    box.add(*b);
  }
  return box;
}

std::optional<PixelBox> extent_bound(std::span<const std::optional<PixelBox>> object_bounds) {
  PixelBox box;
  for (const std::optional<PixelBox>& b : object_bounds) {
    if (!b) return std::nullopt;
    box.add(*b);
  }
  return box;
}

PixelBox coverage_box(const Frame& f) {
  PixelBox box;
  for (int y = 0; y < f.coverage.height(); ++y) {
    const uint8_t* row = f.coverage.row(y);
    int x0 = 0;
    while (x0 < f.coverage.width() && !row[x0]) ++x0;
    if (x0 == f.coverage.width()) continue;
    int x1 = f.coverage.width() - 1;
    while (!row[x1]) --x1;
    box.add(x0 - f.canvas.ax, y - f.canvas.ay);
    box.add(x1 - f.canvas.ax, y - f.canvas.ay);
  }
  return box;
}

}  // namespace cvrsplat::render
