// Renderer rules on hand-built models with known answers, plus the
// LOD rule on the real VLIGHTS.cvr.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "core/cvr_read.h"
#include "render/light_table.h"
#include "render/render.h"
#include "tests/render_fixtures.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

using render::Canvas;
using render::Frame;
using render::Scene;
using render::ViewSpec;

int covered(const Frame& f) {
  int n = 0;
  for (int y = 0; y < f.canvas.height; ++y)
    for (int x = 0; x < f.canvas.width; ++x) n += f.coverage.at(x, y);
  return n;
}

core::Model one_voxel_model(test::FixtureVoxel v, float upp = 2.0f, int frames = 1) {
  core::Model m = test::base_model(frames);
  m.objects.push_back(test::voxel_object({v}, upp, frames));
  return m;
}

// The light quantisation of engine-render §1.1, written out independently
// for an object with identity matrix: L_obj = Rᵀ·L (L defaults to the
// built-in (−1, 1, 1)/√3).
render::LightAngles expected_light(int facing, std::array<double, 3> l = {-0.57735, 0.57735, 0.57735}) {
  const double a = double(float(facing * double(0.785375f)));
  double x = std::cos(a) * l[0] + std::sin(a) * l[1];
  double y = -std::sin(a) * l[0] + std::cos(a) * l[1];
  double z = l[2];
  if (z < 0) { x = -x; y = -y; z = -z; }
  double phi = std::atan2(y, x);
  if (phi < 0) phi += 2 * std::numbers::pi;
  render::LightAngles r;
  r.a2L = int(std::acos(z) * 23 / (std::numbers::pi / 2) + 0.5);
  r.a1L = int(phi * 89 / (2 * std::numbers::pi) + 0.5) % 89;
  return r;
}

TEST(LightTable, ClosedFormGivesTheDocumentedSamples) {
  const render::LightAngles a = expected_light(0);
  EXPECT_EQ(a.a2L, 14);
  EXPECT_EQ(a.a1L, 33);
  const uint8_t* row = render::light_row(a);
  EXPECT_EQ(row[0], 8);
  EXPECT_EQ(row[44], 10);
  EXPECT_EQ(row[89], 7);
  EXPECT_EQ(row[1000], 13);
  EXPECT_EQ(row[2047], 9);
  EXPECT_EQ(render::light_table_entry(0, 2137), 0);  // unreachable padding
}

// The table is built from shared sines and cosines; every entry equals the
// closed form evaluated on its own, padding included.
TEST(LightTable, TableEqualsTheClosedFormAtEveryEntry) {
  const uint8_t* t = render::light_table();
  int differing = 0;
  for (int r = 0; r < render::kLtRows; ++r)
    for (int j = 0; j < render::kLtCols; ++j)
      differing += t[r * render::kLtCols + j] != render::light_table_entry(r, j);
  EXPECT_EQ(differing, 0);
}

// Rows are built on first use, from several threads at once in a batch job: each row read
// through light_table_row, concurrently and in any order, is the closed form and is the row
// of the whole table (one storage, built once).
TEST(LightTable, RowsBuiltOnFirstUseAreTheClosedForm) {
  std::vector<std::thread> threads;
  std::array<int, 2> differing{};
  for (int k = 0; k < 2; ++k)
    threads.emplace_back([k, &differing] {
      for (int i = 0; i < render::kLtRows; ++i) {
        const int r = k ? render::kLtRows - 1 - i : i;
        const uint8_t* row = render::light_table_row(r);
        for (int j = 0; j < render::kLtCols; ++j) differing[k] += row[j] != render::light_table_entry(r, j);
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(differing[0] + differing[1], 0);
  for (int r = 0; r < render::kLtRows; ++r)
    EXPECT_EQ(render::light_table_row(r), render::light_table() + r * render::kLtCols);
}

TEST(LightTable, BuiltinLightOfAnUnrotatedObjectIsRow14Column33) {
  const core::Model m = one_voxel_model({0, 0, 0, 0, 1});
  render::PreparedView v;
  ViewSpec spec;
  spec.light = render::kBuiltinLight;
  render::prepare_view(Scene::of(m), spec, render::game_cell(0), v);
  ASSERT_EQ(v.objects.size(), 1u);
  EXPECT_EQ(v.objects[0].light.a2L, 14);
  EXPECT_EQ(v.objects[0].light.a1L, 33);
  const auto l = render::light_vector(-2, 2, 2);  // any length, normalised as the game does
  ASSERT_TRUE(l);
  spec.light = *l;
  render::prepare_view(Scene::of(m), spec, render::game_cell(0), v);
  EXPECT_EQ(v.objects[0].light.a2L, 14);
  EXPECT_EQ(v.objects[0].light.a1L, 33);
}

uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

// engine-details §7, "The shipped light": (6, 4, 15) normalised in double,
// stored float32, is the default of every view.
TEST(LightTable, ShippedLightIsTheGamesFloat32VectorAndTheDefault) {
  const render::ViewSpec spec;
  EXPECT_EQ(bits(spec.light[0]), 0x3eb8941fu);
  EXPECT_EQ(bits(spec.light[1]), 0x3e761ad3u);
  EXPECT_EQ(bits(spec.light[2]), 0x3f66b926u);
  const auto l = render::light_vector(6, 4, 15);
  ASSERT_TRUE(l);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bits((*l)[i]), bits(render::kShippedLight[i])) << i;
  EXPECT_EQ(bits(render::kBuiltinLight[0]), bits(-0.57735f));  // the exe's constants, not 1/√3 rounded
  EXPECT_FALSE(render::light_vector(0, 0, 0));
  EXPECT_FALSE(render::light_vector(std::nan(""), 1, 1));
  EXPECT_FALSE(spec.shadow_light);

  const core::Model m = one_voxel_model({0, 0, 0, 0, 1});
  render::PreparedView v;
  for (int facing : {0, 3, 6}) {
    ViewSpec f;
    f.facing = facing;
    render::prepare_view(Scene::of(m), f, render::game_cell(0), v);
    const auto want = expected_light(facing, {6 / std::sqrt(277.0), 4 / std::sqrt(277.0), 15 / std::sqrt(277.0)});
    EXPECT_EQ(v.objects[0].light.a2L, want.a2L) << facing;
    EXPECT_EQ(v.objects[0].light.a1L, want.a1L) << facing;
  }
}

// cvr-format §4.2/§4.4 and engine-details §1.4 in double: pixel =
// anchor + floor(s·q + 0.5), q = C·R·(upp·v).
std::array<double, 2> expected_screen(int facing, const std::array<int, 3>& v, double upp, double s) {
  const double a = double(float(facing * double(0.785375f)));
  const double p[3] = {upp * v[0], upp * v[1], upp * v[2]};
  const double r0 = std::cos(a) * p[0] - std::sin(a) * p[1];
  const double r1 = std::sin(a) * p[0] + std::cos(a) * p[1];
  const double c = std::cos(double(1.0466667f)), sn = std::sin(double(1.0466667f));
  return {s * r0 + 0.5, s * (c * r1 - sn * p[2]) + 0.5};
}

TEST(Render, OneVoxelLandsOnThePredictedPixelWithThePredictedLevel) {
  const std::array<std::array<int, 3>, 4> candidates = {
      {{37, -21, 55}, {-44, 13, 71}, {19, 52, -8}, {-7, -33, 40}}};
  const double s = double(0.07f);
  for (int facing = 0; facing < 8; ++facing) {
    // A voxel whose screen position is not within 0.03 px of a rounding edge,
    // so the fixed-point error (< 3/256 px) cannot move it.
    std::array<int, 3> v{};
    std::array<double, 2> q{};
    bool found = false;
    for (const auto& c : candidates) {
      q = expected_screen(facing, c, 2.0, s);
      const double fx = q[0] - std::floor(q[0]), fy = q[1] - std::floor(q[1]);
      if (fx > 0.03 && fx < 0.97 && fy > 0.03 && fy < 0.97) { v = c; found = true; break; }
    }
    ASSERT_TRUE(found) << facing;
    const int normal = 1000, colour = 77;
    const core::Model m = one_voxel_model({v[0], v[1], v[2], normal, colour});
    ViewSpec spec;
    spec.facing = facing;
    spec.light = render::kBuiltinLight;
    spec.canvas = Canvas{200, 200, 100, 100};
    const Frame f = render::render_view(Scene::of(m), spec);
    ASSERT_EQ(covered(f), 1) << facing;
    const int px = 100 + int(std::floor(q[0])), py = 100 + int(std::floor(q[1]));
    ASSERT_EQ(f.coverage.at(px, py), 1) << "facing " << facing;
    const render::LightAngles a = expected_light(facing);
    const int level = render::light_table_entry(a.a2L, normal + 89 - a.a1L);
    EXPECT_EQ(f.index.at(px, py), m.shade_at(level, colour)) << "facing " << facing;
  }
}

TEST(Render, TwoByTwoSplatStartsExactlyAboveHalfAPixel) {
  const core::Model m = one_voxel_model({0, 0, 0, 0, 1}, 2.0f);
  ViewSpec spec;
  spec.canvas = Canvas{40, 40, 20, 20};
  spec.scale = 0.25f;  // s·upp = 0.5 exactly: one pixel
  EXPECT_EQ(covered(render::render_view(Scene::of(m), spec)), 1);
  spec.scale = std::nextafter(0.25f, 1.0f);
  const Frame f = render::render_view(Scene::of(m), spec);
  EXPECT_EQ(covered(f), 4);
  for (int y = 20; y <= 21; ++y)
    for (int x = 20; x <= 21; ++x) EXPECT_EQ(f.coverage.at(x, y), 1) << x << "," << y;
}

TEST(Render, EdgeRuleDropsLastColumnSmallVoxelsAndMovesBlocksInward) {
  const core::Model m = one_voxel_model({0, 0, 0, 0, 1}, 2.0f);
  ViewSpec spec;
  spec.canvas = Canvas{10, 10, 9, 4};  // the voxel lands on the anchor: last column
  Frame f = render::render_view(Scene::of(m), spec);
  EXPECT_EQ(covered(f), 0);
  EXPECT_EQ(f.clip.clipped, 1u);
  spec.canvas = Canvas{10, 10, 4, 9};  // last row
  EXPECT_EQ(covered(render::render_view(Scene::of(m), spec)), 0);
  spec.canvas = Canvas{10, 10, 8, 4};  // next to it: drawn
  EXPECT_EQ(covered(render::render_view(Scene::of(m), spec)), 1);
  spec.scale = 0.3f;                   // 2×2 at the last column and row: moved inward
  spec.canvas = Canvas{10, 10, 9, 9};
  f = render::render_view(Scene::of(m), spec);
  EXPECT_EQ(covered(f), 4);
  EXPECT_EQ(f.coverage.at(8, 8) + f.coverage.at(9, 8) + f.coverage.at(8, 9) + f.coverage.at(9, 9), 4);
}

TEST(Render, DepthTieKeepsTheFirstVoxelInStreamOrder) {
  core::Model m = test::base_model();
  m.objects.push_back(test::voxel_object({{0, 0, 0, 0, 1}, {0, 0, 0, 0, 2}}, 2.0f));
  ViewSpec spec;
  spec.light_model = render::LightModel::flat;
  spec.level = 5;
  const Frame f = render::render_view(Scene::of(m), spec);
  EXPECT_EQ(f.index.at(50, 50), m.shade_at(5, 1));
}

TEST(Render, JumpGroupsStopAtTheDeclaredCount) {
  core::Model m = test::base_model();
  m.objects.push_back(test::voxel_object({{0, 0, 0, 0, 1}, {5, 0, 0, 0, 1}, {10, 0, 0, 0, 1}}, 2.0f));
  auto& lod = m.objects[0].lods[0];
  for (auto& c : lod.chains) c.entries = 2;  // one voxel + STOP each
  lod.declared_count = 3;                    // sums 0, 2 < 3 are drawn; 4 is not
  EXPECT_EQ(covered(render::render_view(Scene::of(m), ViewSpec{})), 2);
}

TEST(Render, HiddenFlagHidesAnObjectInThatFrame) {
  core::Model m = one_voxel_model({0, 0, 0, 0, 1}, 2.0f, 2);
  m.objects[0].anim.flags[1] = 0x80;
  ViewSpec spec;
  EXPECT_EQ(covered(render::render_view(Scene::of(m), spec)), 1);
  spec.frame = 1;
  EXPECT_EQ(covered(render::render_view(Scene::of(m), spec)), 0);
  spec.frame = 2;  // frames wrap
  EXPECT_EQ(covered(render::render_view(Scene::of(m), spec)), 1);
}

TEST(Render, AnimationFileDrivesGeometryByObjectIndex) {
  const core::Model geom = one_voxel_model({0, 0, 0, 0, 1});
  core::Model anim = test::base_model(1);
  core::Object a;
  a.has_animation = true;
  a.anim.flags = {0};
  a.anim.location = {core::Vec3f{150, 0, 0}};  // 150·0.07 = 10.5 px to the right
  a.anim.matrix = {core::Mat3f{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  anim.objects.push_back(a);
  const Frame own = render::render_view(Scene::of(geom), ViewSpec{});
  const Frame driven = render::render_view(Scene::of(geom, &anim), ViewSpec{});
  EXPECT_EQ(own.coverage.at(50, 50), 1);
  EXPECT_EQ(driven.coverage.at(50, 50), 0);
  EXPECT_EQ(driven.coverage.at(60, 50) + driven.coverage.at(61, 50), 1);
  core::Model same = geom;
  same.objects[0].anim = a.anim;
  EXPECT_TRUE(render::render_view(Scene::of(same), ViewSpec{}).index == driven.index);
}

TEST(Render, MaterialPathUsesTheTableWherePresent) {
  core::Model m = one_voxel_model({0, 0, 0, 0, 9});
  ViewSpec spec;
  spec.light_model = render::LightModel::flat;
  spec.level = 7;
  spec.colour = render::ColourPath::material;
  Frame f = render::render_view(Scene::of(m), spec);
  const auto& p = m.palette[m.shade_at(7, 9)];
  EXPECT_EQ(f.rgb555.at(50, 50), ((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3));
  core::Material mat;
  for (int k = 0; k < 24 * 256; ++k) mat.table[k] = uint16_t((k * 37) & 0x7FFF);
  m.material = mat;
  f = render::render_view(Scene::of(m), spec);
  const uint16_t v = mat.table[7 * 256 + 9];
  EXPECT_EQ(f.rgb555.at(50, 50), v);
  const auto w = [](unsigned c) { return uint8_t((c << 3) | (c >> 2)); };
  EXPECT_EQ(f.rgba.at(50, 50), (render::Rgba8{w((v >> 10) & 31), w((v >> 5) & 31), w(v & 31), 255}));
  EXPECT_EQ(f.rgba.at(0, 0).a, 0);
}

TEST(Render, LambertLightsTheSideFacingTheLight) {
  const core::Model m = one_voxel_model({0, 0, 0, 0, 4});  // normal code 0: straight up (+c2)
  ViewSpec spec;
  spec.light_model = render::LightModel::lambert;
  spec.light = core::Vec3f{0, 0, 1};  // toward the light: up
  EXPECT_EQ(render::render_view(Scene::of(m), spec).index.at(50, 50), m.shade_at(23, 4));
  spec.light_travels = true;          // light travelling up: the top is unlit
  EXPECT_EQ(render::render_view(Scene::of(m), spec).index.at(50, 50), m.shade_at(0, 4));
  spec.light = core::Vec3f{1, 0, -1};  // travelling down at 45°: cos = 0.707
  EXPECT_EQ(render::render_view(Scene::of(m), spec).index.at(50, 50), m.shade_at(16, 4));
}

TEST(Render, ColourTableOverrideCanDrawIndexZero) {
  const core::Model m = one_voxel_model({0, 0, 0, 0, 3});
  render::ColourTable zero{};
  Scene scene = Scene::of(m);
  scene.parts[0].colour_table = &zero;
  const Frame f = render::render_view(scene, ViewSpec{});
  EXPECT_EQ(f.coverage.at(50, 50), 1);
  EXPECT_EQ(f.index.at(50, 50), 0);
}

TEST(Render, CoverSplatLeavesNoHolesInASolidBallAtZoom48) {
  // Voxels of 10 units are 2.8 px at zoom 48: the engine's 2×2 splat leaves
  // gaps there, the cover splat must not.
  core::Model m = test::base_model();
  m.objects.push_back(test::voxel_object(test::ball_shell(8), 10.0f));
  const double radius_px = 8 * 10.0 * double(0.07f) * 64 / 16;
  auto holes_in_disc = [&](const Frame& f) {
    const double cx = f.canvas.ax + 0.5, cy = f.canvas.ay + 0.5;
    int holes = 0, inside = 0;
    for (int y = 0; y < f.canvas.height; ++y)
      for (int x = 0; x < f.canvas.width; ++x)
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= radius_px - 2) {
          ++inside;
          holes += !f.coverage.at(x, y);
        }
    EXPECT_GT(inside, 1000);
    return holes;
  };
  for (int facing = 0; facing < 8; ++facing) {
    ViewSpec spec;
    spec.zoom = 48;
    spec.facing = facing;
    EXPECT_GT(holes_in_disc(render::render_view(Scene::of(m), spec)), 0) << "facing " << facing;
    spec.splat = render::SplatMode::cover;
    EXPECT_EQ(holes_in_disc(render::render_view(Scene::of(m), spec)), 0) << "facing " << facing;
  }
}

TEST(Render, FitGrowsTheCanvasSoNothingIsClipped) {
  const core::Model m = one_voxel_model({400, 0, 0, 0, 1});  // 56 px right of the anchor
  ViewSpec spec;
  EXPECT_EQ(covered(render::render_view(Scene::of(m), spec)), 0);
  spec.fit = true;
  Canvas first{};
  for (int facing = 0; facing < 8; ++facing) {
    spec.facing = facing;
    const Frame f = render::render_view(Scene::of(m), spec);
    if (facing == 0) first = f.canvas;
    EXPECT_EQ(f.canvas, first);
    EXPECT_EQ(covered(f), 1) << facing;
    EXPECT_EQ(f.clip.clipped, 0u);
  }
  EXPECT_GE(first.width, 100);
  EXPECT_GE(first.ax, 50);
}

TEST(Render, FitPassesOnlyTheFramesThatCanDiffer) {
  // Fuzz finding (fuzz_render timeout): FRAME_COUNTER 67,174,400 and no
  // animation tracks made --fit prepare 8 views for each of those frames.
  core::Model m = one_voxel_model({400, 0, 0, 0, 1}, 2.0f, 3);
  m.objects[0].anim.location[2] = {0, 0, 300};  // the last tracked frame lifts it
  ViewSpec spec;
  spec.fit = true;
  render::PreparedView scratch;
  const Canvas tracked = render::resolve_canvas(Scene::of(m), spec, scratch);
  EXPECT_GT(tracked.height, render::game_cell(0).height);  // frame 2 counted
  m.frames = 67'174'400;  // frames past the tracks take the untransformed pose of frame 0
  EXPECT_EQ(render::resolve_canvas(Scene::of(m), spec, scratch), tracked);
  const core::Model still = one_voxel_model({400, 0, 0, 0, 1});
  core::Model untracked = still;
  untracked.frames = 67'174'400;
  untracked.objects[0].has_animation = false;
  untracked.objects[0].anim = {};
  EXPECT_EQ(render::resolve_canvas(Scene::of(untracked), spec, scratch),
            render::resolve_canvas(Scene::of(still), spec, scratch));
}

TEST(Render, AbsurdScalesAndMatricesStayDefined) {
  // Untrusted files can carry any float: huge or NaN sizes and matrices must
  // render (to nothing or to clamped boxes) without undefined behaviour.
  for (float upp : {1e30f, -1e30f, std::nanf(""), 1e-30f}) {
    core::Model m = one_voxel_model({3, -2, 7, 100, 1}, upp, 2);
    m.objects[0].anim.matrix[1] = core::Mat3f{std::nanf(""), 0, 0, 0, 1e38f, 0, 0, 0, -1e38f};
    for (int frame : {0, 1})
      for (auto splat : {render::SplatMode::engine, render::SplatMode::cover})
        for (auto lm : {render::LightModel::engine, render::LightModel::lambert}) {
          ViewSpec spec;
          spec.frame = frame;
          spec.splat = splat;
          spec.light_model = lm;
          const Frame f = render::render_view(Scene::of(m), spec);
          EXPECT_EQ(f.canvas, render::game_cell(0));
        }
    render::PreparedView v;  // the extent --fit would use stays clamped
    render::prepare_view(Scene::of(m), ViewSpec{}, render::game_cell(0), v);
    const render::PixelBox box = render::view_extent(v);
    EXPECT_GE(box.x0, -render::kMaxExtent);
    EXPECT_LE(box.x1, render::kMaxExtent + 1);
    EXPECT_GE(box.y0, -render::kMaxExtent);
    EXPECT_LE(box.y1, render::kMaxExtent + 1);
  }
}

TEST(Render, LodRulePicksLod4OfVlightsAtZoom0) {
  const std::string path = test::find_ci(test::smac_dir(), "VLIGHTS.cvr");
  if (path.empty()) GTEST_SKIP() << "VLIGHTS.cvr not found (real data absent)";
  auto m = core::load_cvr(path);
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  render::PreparedView v;
  render::prepare_view(Scene::of(*m), ViewSpec{}, render::game_cell(0), v);
  int chains = 0;
  for (const auto& o : v.objects)
    if (m->objects[o.object].lods.size() == 5) {
      ++chains;
      EXPECT_EQ(o.lod_index, 4);
      EXPECT_FALSE(o.small);  // 0.96 px: 2×2 splats
    }
  EXPECT_GT(chains, 0);
  ViewSpec forced;
  forced.lod = 1;
  render::prepare_view(Scene::of(*m), forced, render::game_cell(0), v);
  for (const auto& o : v.objects)
    if (m->objects[o.object].lods.size() == 5) {
      EXPECT_EQ(o.lod_index, 1);
    }
}

}  // namespace
}  // namespace cvrsplat
