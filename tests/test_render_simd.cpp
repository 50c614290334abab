// The Highway kernels against the scalar references, bit for bit, on every
// compiled and supported target: every real file × 8 facings × frames 0 and
// last × zooms −8, 0, 16 (index, depth, X1R5G5B5, clip counts and the
// objects' position bounds), plus the
// cover splat and a hand-built model on every target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <hwy/targets.h>
#include <string>
#include <vector>

#include "core/cvr_read.h"
#include "render/render.h"
#include "tests/render_fixtures.h"
#include "tests/real_views.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

#if CVRSPLAT_FORCE_SCALAR
TEST(SplatSimd, ForcedScalar) { GTEST_SKIP() << "built with CVRSPLAT_FORCE_SCALAR: no SIMD kernel"; }
#else

// Draws VIEW with the reference and with the dispatched kernel on every
// target, and takes every object's position bounds (the extent pass) both
// ways; counts the (view, target) pairs that differed.
struct Checker {
  render::Frame ref, fast;
  std::vector<render::PositionBounds> ref_bounds;
  int views = 0, mismatches = 0;

  void check(const render::PreparedView& view, const render::PaletteRgb& pal, const std::string& what) {
    render::draw_prepared(view, pal, ref, render::kOutIndex, render::Kernel::scalar);
    ref_bounds.clear();
    for (const auto& o : view.objects) ref_bounds.push_back(render::object_bounds_scalar(view, o));
    ++views;
    for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
      hwy::SetSupportedTargetsForTest(target);
      render::draw_prepared(view, pal, fast, render::kOutIndex, render::Kernel::best);
      bool same_bounds = true;
      for (size_t i = 0; i < view.objects.size(); ++i)
        same_bounds = same_bounds && render::object_bounds(view, view.objects[i]) == ref_bounds[i];
      const bool same = same_bounds && ref.index == fast.index && ref.depth == fast.depth &&
                        (!view.want_rgb555 || ref.rgb555 == fast.rgb555) &&
                        ref.clip.voxels == fast.clip.voxels && ref.clip.clipped == fast.clip.clipped;
      if (!same && ++mismatches <= 10)
        ADD_FAILURE() << what << " differs on target " << hwy::TargetName(target);
    }
    hwy::SetSupportedTargetsForTest(0);
  }
};

TEST(SplatSimd, BitIdenticalToScalarOnEveryRealFile) {
  Checker chk;
  render::PreparedView view;
  int drawn_voxels = 0;
  const int files = test::for_each_real_view(
      {-8, 0, 16}, [](const std::string&, const core::Model&, const render::Scene&) {},
      [&](const std::string& path, const core::Model& m, const render::Scene& scene, render::ViewSpec spec) {
        spec.colour = m.material ? render::ColourPath::material : render::ColourPath::palette;
        render::prepare_view(scene, spec, render::game_cell(spec.zoom), view);
        chk.check(view, scene.rgb(),
                  path + " zoom " + std::to_string(spec.zoom) + " frame " + std::to_string(spec.frame) +
                      " facing " + std::to_string(spec.facing));
        drawn_voxels += int(chk.ref.clip.voxels);
      });
  if (files == 0) GTEST_SKIP() << "real data absent (../shared/testdata/smac)";
  EXPECT_EQ(chk.mismatches, 0);
  EXPECT_GT(drawn_voxels, 0);
  std::printf("simd: %d views x %zu targets compared\n", chk.views,
              hwy::SupportedAndGeneratedTargets().size());
}

TEST(SplatSimd, CoverSplatAndLongChainsMatchOnEveryTarget) {
  core::Model m = test::base_model();
  m.objects.push_back(test::voxel_object(test::ball_shell(9), 6.0f));
  // A long plain chain too: a 600-voxel walk that wanders and wraps around.
  core::Object o = test::voxel_object({}, 3.0f);
  auto& lod = o.lods[0];
  lod.flags = 0;
  core::Chain c;
  c.start = {-20, 3, 0};
  int16_t p[3] = {-20, 3, 0};
  for (int i = 0; i < 600; ++i) {
    const int d = (i * 7 + i / 13) % 26;
    const auto st = core::direction_steps()[d];
    p[0] = int16_t(p[0] + st.dx); p[1] = int16_t(p[1] + st.dy); p[2] = int16_t(p[2] + st.dz);
    lod.voxels.x.push_back(p[0]); lod.voxels.y.push_back(p[1]); lod.voxels.z.push_back(p[2]);
    lod.voxels.normal.push_back(uint16_t((i * 131) % 2048));
    lod.voxels.colour.push_back(uint8_t(i));
    lod.voxels.dir.push_back(uint8_t(d));
  }
  c.count = c.entries = 600;
  lod.chains = {c};
  m.objects.push_back(o);
  Checker chk;
  render::PreparedView view;
  for (int facing = 0; facing < 8; ++facing)
    for (auto splat : {render::SplatMode::engine, render::SplatMode::cover}) {
      render::ViewSpec spec;
      spec.zoom = 48;
      spec.facing = facing;
      spec.splat = splat;
      spec.colour = render::ColourPath::material;
      render::prepare_view(render::Scene::of(m), spec, render::Canvas{120, 90, 60, 60}, view);
      chk.check(view, m.palette, "fixture facing " + std::to_string(facing));
    }
  EXPECT_EQ(chk.mismatches, 0);
}

// A chain that keeps stepping back over the voxels it has just drawn: within
// one vector of plots the same pixel comes back in lanes that are not
// adjacent, often at the same depth, and every voxel has its own colour, so
// a tie won by the wrong (later) voxel shows in the index buffer. Small
// voxels put many lanes on one pixel (the conflict resolve's long groups).
TEST(SplatSimd, RevisitedPixelsAndTiesMatchOnEveryTarget) {
  core::Model m = test::base_model();
  core::Object o = test::voxel_object({}, 1.0f);
  auto& lod = o.lods[0];
  lod.flags = 0;
  const int moves[][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 1, 0},
                          {-1, 0, 0}, {0, -1, 0}, {1, 1, 0}, {0, 0, 1}, {-1, -1, -1}, {1, 0, 0}};
  core::Chain c;
  c.start = c.origin = {0, 0, 0};
  int16_t p[3] = {0, 0, 0};
  for (int i = 0; i < 700; ++i) {
    const int* mv = moves[(i + i / 37) % 12];
    p[0] = int16_t(p[0] + mv[0]); p[1] = int16_t(p[1] + mv[1]); p[2] = int16_t(p[2] + mv[2]);
    lod.voxels.x.push_back(p[0]); lod.voxels.y.push_back(p[1]); lod.voxels.z.push_back(p[2]);
    lod.voxels.normal.push_back(uint16_t((i * 37) % 2048));
    lod.voxels.colour.push_back(uint8_t(i));
    lod.voxels.dir.push_back(uint8_t(test::dir_of(mv[0], mv[1], mv[2])));
  }
  c.count = c.entries = 700;
  lod.chains = {c};
  Checker chk;
  render::PreparedView view;
  for (float upp : {0.25f, 1.0f, 4.0f}) {
    lod.units_per_voxel = upp;
    core::Model mm = m;
    mm.objects = {o};
    for (int zoom : {-8, 0, 16})
      for (int facing = 0; facing < 8; ++facing) {
        render::ViewSpec spec;
        spec.zoom = zoom;
        spec.facing = facing;
        spec.colour = render::ColourPath::material;
        render::prepare_view(render::Scene::of(mm), spec, render::game_cell(zoom), view);
        chk.check(view, mm.palette,
                  "revisits upp " + std::to_string(upp) + " zoom " + std::to_string(zoom) + " facing " +
                      std::to_string(facing));
      }
  }
  EXPECT_EQ(chk.mismatches, 0);
  EXPECT_GT(chk.ref.clip.voxels, 0u);
}
#endif

}  // namespace
}  // namespace cvrsplat
