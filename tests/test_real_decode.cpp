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

// core/model.h "Storage": a decoded model's arrays are views into one arena
// block, sized by the bound of cvr_read.cpp (10/3 of the bytes after the
// first array's chunk); a copy owns its arrays, and a moved Model keeps its
// views valid after the object it was moved from is gone (ASan checks it).
TEST(RealDecode, EachModelIsOneArenaBlock) {
  REQUIRE_SMAC();
  size_t checked = 0;
  for (const auto& path : test::smac_cvr_files()) {
    core::Model copy, moved;
    size_t arrays = 0, borrowed = 0;
    {
      auto bytes = core::read_file_bytes(path);
      ASSERT_TRUE(bytes.ok());
      auto m = core::read_cvr(*bytes);
      ASSERT_TRUE(m.ok()) << m.error().to_string();
      auto count = [&](const auto& a) {
        arrays += !a.empty();
        borrowed += !a.empty() && a.borrowed();
      };
      for (const auto& o : m->objects) {
        for (const auto& b : o.lods) {
          const auto& v = b.voxels;
          count(v.x), count(v.y), count(v.z), count(v.normal), count(v.colour), count(v.dir), count(b.chains);
        }
        count(o.anim.flags), count(o.anim.location), count(o.anim.matrix);
      }
      EXPECT_EQ(borrowed, arrays) << path;
      if (arrays == 0) continue;
      ++checked;
      EXPECT_EQ(m->arena.blocks(), 1u) << path;
      EXPECT_LE(m->arena.capacity(), bytes->size() * 10 / 3 + 64) << path;
      EXPECT_LE(m->arena.used(), m->arena.capacity()) << path;
      copy = *m;
      moved = std::move(*m);
    }
    EXPECT_EQ(copy.arena.blocks(), 0u);
    ASSERT_EQ(copy.objects.size(), moved.objects.size());
    for (size_t i = 0; i < copy.objects.size(); ++i) {
      const auto& a = copy.objects[i];
      const auto& b = moved.objects[i];
      EXPECT_EQ(a.anim.matrix, b.anim.matrix) << path;
      ASSERT_EQ(a.lods.size(), b.lods.size());
      for (size_t l = 0; l < a.lods.size(); ++l) {
        EXPECT_FALSE(a.lods[l].voxels.x.borrowed());
        EXPECT_EQ(a.lods[l].voxels.x, b.lods[l].voxels.x) << path;
        EXPECT_EQ(a.lods[l].voxels.dir, b.lods[l].voxels.dir) << path;
        EXPECT_EQ(a.lods[l].chains.size(), b.lods[l].chains.size()) << path;
      }
    }
  }
  EXPECT_GE(checked, 90u);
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
