// Every real game file decodes, with the counts of cvr-format §6.
#include <gtest/gtest.h>

#include "core/cvr_read.h"
#include "tests/testutil.h"

using namespace cvrsplat;

namespace {

core::Model load(const std::string& name) {
  auto m = core::load_cvr(test::find_ci(test::smac_dir(), name));
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().to_string());
  return m.ok() ? std::move(m).value() : core::Model{};
}

#define REQUIRE_SMAC() \
  if (test::smac_dir().empty()) GTEST_SKIP() << "no real game files (set CVRSPLAT_SMAC or ../shared/testdata/smac)"

}  // namespace

TEST(RealDecode, AllFilesWithTheDocumentedTotals) {
  REQUIRE_SMAC();
  size_t files = 0, objects = 0, with_geometry = 0, lods = 0, voxels = 0, material = 0;
  for (const auto& path : test::smac_cvr_files()) {
    auto m = core::load_cvr(path);
    ASSERT_TRUE(m.ok()) << m.error().to_string();
    ++files;
    material += m->material.has_value();
    for (const auto& o : m->objects) {
      ++objects;
      with_geometry += !o.lods.empty();
      for (const auto& b : o.lods) {
        ++lods;
        voxels += b.voxels.size();
        EXPECT_TRUE(b.fills_bbox()) << path << " object " << o.name;
        EXPECT_EQ(b.chains_drawn_by_engine(), b.chains.size()) << path;
      }
      if (o.has_animation) {
        EXPECT_EQ(o.anim.flags.size(), m->frames);
        EXPECT_EQ(o.anim.location.size(), m->frames);
        EXPECT_EQ(o.anim.matrix.size(), m->frames);
      }
    }
  }
  EXPECT_EQ(files, 100u);
  EXPECT_EQ(objects, 228u);
  EXPECT_EQ(with_geometry, 188u);
  EXPECT_EQ(lods, 192u);
  EXPECT_EQ(voxels, 1834020u);
  EXPECT_EQ(material, 9u);
}

TEST(RealDecode, InfantryHas58ObjectsAnd17Frames) {
  REQUIRE_SMAC();
  const auto m = load("VI.cvr");
  EXPECT_EQ(m.objects.size(), 58u);
  EXPECT_EQ(m.frames, 17u);
}

TEST(RealDecode, VlightsLodChain) {
  REQUIRE_SMAC();
  const auto m = load("VLIGHTS.cvr");
  std::vector<size_t> counts;
  for (const auto& o : m.objects)
    for (const auto& b : o.lods) counts.push_back(b.voxels.size());
  EXPECT_EQ(counts, (std::vector<size_t>{1730, 1025, 565, 314, 184}));
  // §1.3: successive LODs grow ×1.3 in units per voxel.
  const auto& lods = m.objects[0].lods;
  for (size_t k = 1; k < lods.size(); ++k)
    EXPECT_NEAR(lods[k].units_per_voxel / lods[k - 1].units_per_voxel, 1.3, 1e-3);
}

TEST(RealDecode, FirstVoxelOfA) {
  REQUIRE_SMAC();
  const auto m = load("A.cvr");
  ASSERT_FALSE(m.objects.empty());
  ASSERT_FALSE(m.objects[0].lods.empty());
  const auto& v = m.objects[0].lods[0].voxels;
  ASSERT_GT(v.size(), 0u);
  EXPECT_EQ(v.x[0], -39);
  EXPECT_EQ(v.y[0], 1);
  EXPECT_EQ(v.z[0], 3);
  EXPECT_EQ(v.normal[0], 1207);
  EXPECT_EQ(v.colour[0], 72);
  // §1.3: the first group's G + PositionOffset equals the header's +0x20.
  EXPECT_EQ(m.objects[0].lods[0].chains[0].start, m.objects[0].lods[0].start);
}
