// Composed sheet columns (sheet/sheet_compose.h) against every view drawn
// alone by the scalar reference kernel: the same bytes in every layer, for
// every real file with more than one frame and for animated unit sheets
// (one design per chassis, and the natives), with the game's data; and unit
// sheets whose views come from a PrepareCache shared between designs
// (render/prepare_cache.h), as the units command draws them.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "core/cvr_read.h"
#include "sheet/sheet.h"
#include "units/unit_catalogue.h"
#include "units/unit_scene.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

void expect_same_sheet(const sheet::Sheet& a, const sheet::Sheet& b, const std::string& what) {
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_EQ(a.cell.width, b.cell.width) << what;
  EXPECT_EQ(a.cell.ax, b.cell.ax) << what;
  EXPECT_EQ(a.cell.ay, b.cell.ay) << what;
  EXPECT_TRUE(a.rgba == b.rgba) << what << ": rgba";
  EXPECT_TRUE(a.index == b.index) << what << ": index";
  EXPECT_TRUE(a.coverage == b.coverage) << what << ": coverage";
  EXPECT_TRUE(a.shadow == b.shadow) << what << ": shadow";
  EXPECT_TRUE(a.composite == b.composite) << what << ": composite";
}

// SPEC composed against SPEC drawn view by view with the scalar kernel.
void check(const render::Scene& scene, sheet::SheetSpec spec, const std::string& what) {
  spec.compose = true;
  spec.kernel = render::Kernel::best;
  const sheet::Sheet composed = test::made_sheet(scene, spec, what);
  spec.compose = false;
  spec.kernel = render::Kernel::scalar;
  spec.prepare_cache = nullptr;  // the reference prepares every view itself
  const sheet::Sheet alone = test::made_sheet(scene, spec, what);
  if (::testing::Test::HasFailure()) return;  // made_sheet reported it
  expect_same_sheet(composed, alone, what);
}

sheet::SheetSpec all_layers() {
  sheet::SheetSpec spec;
  spec.indexed = spec.shadow = spec.composite = true;
  return spec;
}

TEST(SheetCompose, EveryRealFileWithFramesEqualsTheScalarViews) {
  int files = 0;
  for (const auto& path : test::sampled_cvr_files()) {
    auto m = core::load_cvr(path);
    ASSERT_TRUE(m) << m.error().to_string();
    if (m->frames < 2) continue;
    const render::Scene scene = render::Scene::of(*m);
    check(scene, all_layers(), path);
    sheet::SheetSpec material = all_layers();
    material.view.colour = render::ColourPath::material;
    material.view.zoom = 16;
    check(scene, material, path + " material zoom 16");
    ++files;
  }
  if (files == 0) GTEST_SKIP() << "no real files with frames in " << test::smac_dir();
  std::printf("%d files with frames\n", files);
}

TEST(SheetCompose, AnimatedUnitsEqualTheScalarViews) {
  if (test::smac_dir().empty()) GTEST_SKIP() << "no game folder";
  auto data = units::load_unit_data(test::smac_dir());
  ASSERT_TRUE(data) << data.error().to_string();
  units::ModelCache cache;
  units::CatalogueFilter f;
  f.natives = true;
  int units = 0, last_chassis = -1;
  for (const auto& s : units::unit_catalogue(data->components, f)) {
    if (!s.native && s.chassis == last_chassis) continue;  // one design per chassis
    auto u = units::build_unit(data->components, s, data->offsets);
    ASSERT_TRUE(u);
    auto scene = units::unit_scene(*data, u.value(), cache, /*animate=*/true);
    if (!scene) continue;  // a file the test folder lacks
    last_chassis = s.chassis;
    sheet::SheetSpec spec = all_layers();
    spec.view.scale_num = u->scale_num;
    spec.view.scale_den = u->scale_den;
    spec.first_frame = 0;
    spec.last_frame = scene->counter_frames - 1;
    check(scene->scene, spec, u->name);
    ++units;
  }
  EXPECT_GT(units, 0);
  std::printf("%d animated unit sheets\n", units);
}

TEST(SheetCompose, UnitSheetsThroughASharedPrepareCacheEqualTheScalarViews) {
  if (test::smac_dir().empty()) GTEST_SKIP() << "no game folder";
  auto data = units::load_unit_data(test::smac_dir());
  ASSERT_TRUE(data) << data.error().to_string();
  units::ModelCache cache;
  int sheets = 0;
  std::vector<int> per_chassis;
  for (const auto& s : units::unit_catalogue(data->components, {})) {
    // Three designs of each chassis: the later ones find its parts prepared.
    if (size_t(s.chassis) >= per_chassis.size()) per_chassis.resize(size_t(s.chassis) + 1);
    if (per_chassis[size_t(s.chassis)] == 3) continue;
    auto u = units::build_unit(data->components, s, data->offsets);
    ASSERT_TRUE(u);
    auto scene = units::unit_scene(*data, u.value(), cache, /*animate=*/true);
    if (!scene) continue;  // a file the test folder lacks
    ++per_chassis[size_t(s.chassis)];
    for (bool animate : {true, false}) {
      sheet::SheetSpec spec;
      spec.view.scale_num = u->scale_num;
      spec.view.scale_den = u->scale_den;
      spec.prepare_cache = &cache.prepared();
      spec.first_frame = 0;
      spec.last_frame = animate ? scene->counter_frames - 1 : 0;  // one column: every view drawn alone
      check(scene->scene, spec, u->name + (animate ? " animated" : ""));
      ++sheets;
    }
  }
  EXPECT_GT(sheets, 0);
  EXPECT_GT(cache.prepared().bytes(), 0u);
  std::printf("%d unit sheets through one prepare cache\n", sheets);
}

}  // namespace
}  // namespace cvrsplat
