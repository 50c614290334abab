// cvrsplat::render — a view's extent bounded without walking its voxels.
//
// Every position a view plots is its chain's start plus Mr·(v − start)
// (engine-details §2): linear in the voxel coordinates v, so over the box
// of a LOD block's coordinates it lies between the values at the box's
// corners. extent_bound turns that into a pixel box containing
// view_extent(view) (render.h), and returns it only when it is also safe to
// read the exact extent off the drawn pixels instead: no 32-bit position
// wraps, every depth stays below the 0xFFFF background (so every voxel
// draws its whole footprint on a canvas that clips nothing) and the box is
// within kMaxExtent of the anchor. Then the coverage of the view drawn on
// tight_canvas (render.h) of the bound has view_extent as its bounding box, and sheets
// draw each view once instead of walking it twice.
#pragma once

#include <optional>
#include <span>
#include <unordered_map>

#include "render/render.h"

namespace cvrsplat::render {

// The coordinate box of the voxels of each LOD block of a scene, once per
// scene. With SPEC only the LOD each object is drawn with at the spec's
// scale and forced LOD (choose_lod, prepare.h): a sheet's views all share
// them, and the finest LODs, which hold most voxels, are seldom drawn. A
// LOD without a box has no bound, so its view is sized by the exact extent.
// With CACHE (render/prepare_cache.h) each LOD's box is computed once per
// run and taken from there by every later scene of the same models.
class PrepareCache;
class LodBoxes {
 public:
  struct Box {
    int32_t lo[3], hi[3];
  };
  // The box of LOD's voxels; LOD has at least one.
  static Box of(const core::LodBlock& lod);
  explicit LodBoxes(const Scene& scene, const ViewSpec* spec = nullptr, PrepareCache* cache = nullptr);
  const Box* find(const core::LodBlock* lod) const;

 private:
  std::unordered_map<const core::LodBlock*, Box> boxes_;
};

std::optional<PixelBox> extent_bound(const PreparedView& view, const LodBoxes& boxes);
// The same for one object of the view (an empty box when it plots nothing):
// extent_bound is the union of these, and fails when one of them fails.
std::optional<PixelBox> object_extent_bound(const PreparedView& view, const PreparedObject& object,
                                            const LodBoxes& boxes);
// extent_bound from the objects' bounds taken already (prepare_view hands
// them over, PrepareHints::bounds): their union, or nothing when one is nothing.
std::optional<PixelBox> extent_bound(std::span<const std::optional<PixelBox>> object_bounds);

// The anchor-relative bounding box of the drawn pixels of F (empty if none).
PixelBox coverage_box(const Frame& f);

}  // namespace cvrsplat::render
