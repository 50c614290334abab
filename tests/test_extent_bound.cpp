// extent_bound (render/extent_bound.h) against view_extent: on every real
// file × 8 facings × frames 0 and last × zooms −8, 0, 16 × engine and cover
// splats, the bound holds for the real data, contains the extent, and the
// view drawn on its canvas has exactly view_extent as the box of its pixels.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <string>

#include "render/extent_bound.h"
#include "render/prepare.h"
#include "render/prepare_cache.h"
#include "tests/real_views.h"

namespace cvrsplat {
namespace {

bool contains(const render::PixelBox& outer, const render::PixelBox& inner) {
  return inner.empty() || (outer.x0 <= inner.x0 && outer.y0 <= inner.y0 && outer.x1 >= inner.x1 &&
                           outer.y1 >= inner.y1);
}

TEST(ExtentBound, CoverageOfTheBoundCanvasIsTheExtentOnEveryRealView) {
  render::PreparedView view;
  render::Frame frame;
  std::optional<render::LodBoxes> boxes;
  int views = 0, bounded = 0, wrong = 0;
  const int files = test::for_each_real_view(
      {-8, 0, 16}, [&](const std::string&, const core::Model&, const render::Scene& scene) { boxes.emplace(scene); },
      [&](const std::string& path, const core::Model&, const render::Scene& scene, render::ViewSpec spec) {
        for (auto splat : {render::SplatMode::engine, render::SplatMode::cover}) {
          spec.splat = splat;
          render::prepare_view(scene, spec, render::game_cell(spec.zoom), view);
          const render::PixelBox exact = render::view_extent(view);
          const auto bound = render::extent_bound(view, *boxes);
          ++views;
          if (!bound) continue;
          ++bounded;
          render::retarget_view(view, render::tight_canvas(*bound));
          render::draw_prepared(view, scene.rgb(), frame, render::kOutIndex);
          const render::PixelBox drawn = render::coverage_box(frame);
          const bool same = drawn.x0 == exact.x0 && drawn.y0 == exact.y0 && drawn.x1 == exact.x1 &&
                            drawn.y1 == exact.y1;
          if ((!same || !contains(*bound, exact) || frame.clip.clipped != 0) && ++wrong <= 5)
            ADD_FAILURE() << path << " zoom " << spec.zoom << " frame " << spec.frame << " facing "
                          << spec.facing << " splat " << int(splat) << ": extent (" << exact.x0 << ","
                          << exact.y0 << ")-(" << exact.x1 << "," << exact.y1 << "), drawn (" << drawn.x0
                          << "," << drawn.y0 << ")-(" << drawn.x1 << "," << drawn.y1 << "), bound ("
                          << bound->x0 << "," << bound->y0 << ")-(" << bound->x1 << "," << bound->y1 << ")";
        }
      });
  if (files == 0) GTEST_SKIP() << "real data absent (../shared/testdata/smac)";
  std::printf("extent bound: %d of %d views bounded\n", bounded, views);
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(bounded, views);  // every real view qualifies
}

// LodBoxes made for a spec hold the box of every LOD prepare_view draws at
// its scale and forced LOD (zooms −8, 0, 16 choose different LODs; forced
// LODs 0 and 1 too), so a sheet's views are bounded exactly as with the boxes
// of every LOD; the boxes a PrepareCache keeps (a file's later views take
// them from there) are the same.
TEST(ExtentBound, BoxesForTheSpecBoundEveryDrawnObject) {
  render::PreparedView view;
  std::optional<render::LodBoxes> all;
  std::optional<render::PrepareCache> cache;
  int objects = 0, wrong = 0;
  const int files = test::for_each_real_view(
      {-8, 0, 16},
      [&](const std::string&, const core::Model&, const render::Scene& scene) {
        all.emplace(scene);
        cache.emplace();  // keyed by LOD address: one per file, whose model goes with it
      },
      [&](const std::string& path, const core::Model&, const render::Scene& scene, render::ViewSpec spec) {
        if (spec.facing != 0 && spec.facing != 5) return;  // the LOD does not depend on the facing
        for (int lod : {-1, 0, 1}) {
          spec.lod = lod;
          const render::LodBoxes chosen(scene, &spec, spec.facing == 0 ? nullptr : &*cache);
          render::prepare_view(scene, spec, render::game_cell(spec.zoom), view);
          for (const render::PreparedObject& o : view.objects) {
            ++objects;
            const auto a = render::object_extent_bound(view, o, *all);
            const auto c = render::object_extent_bound(view, o, chosen);
            const bool same = a.has_value() == c.has_value() &&
                              (!a || (a->x0 == c->x0 && a->y0 == c->y0 && a->x1 == c->x1 && a->y1 == c->y1));
            if ((!same || !c) && ++wrong <= 5)
              ADD_FAILURE() << path << " zoom " << spec.zoom << " lod " << lod << " object " << o.object;
          }
        }
      });
  if (files == 0) GTEST_SKIP() << "real data absent (../shared/testdata/smac)";
  EXPECT_EQ(wrong, 0) << "of " << objects << " objects";
  EXPECT_GT(objects, 0);
}

}  // namespace
}  // namespace cvrsplat
