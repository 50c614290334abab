// The .cvr encoder: layout, round trips, real files, the game's
// group-count rule, LOD chains, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <tuple>

#include "core/chunks.h"
#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "tests/golden_inputs.h"
#include "tests/testutil.h"

namespace fs = std::filesystem;
using namespace cvrsplat;

namespace {

using Vox = std::tuple<int, int, int, int, int>;  // x, y, z, normal, colour

std::vector<Vox> voxels_of(const core::LodBlock& b) {
  std::vector<Vox> v;
  for (size_t i = 0; i < b.voxels.size(); ++i)
    v.emplace_back(b.voxels.x[i], b.voxels.y[i], b.voxels.z[i], b.voxels.normal[i], b.voxels.colour[i]);
  std::sort(v.begin(), v.end());
  return v;
}

core::Model decode(const std::vector<uint8_t>& bytes) {
  auto m = core::read_cvr(bytes, "encoded");
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().to_string());
  return m.ok() ? std::move(m).value() : core::Model{};
}

std::vector<uint8_t> encode(const core::Model& m, core::WriteOptions o = {}, core::WriteStats* st = nullptr) {
  auto b = core::write_cvr(m, o, st);
  EXPECT_TRUE(b.ok()) << (b.ok() ? "" : b.error().to_string());
  return b.ok() ? std::move(b).value() : std::vector<uint8_t>{};
}

// Everything but the chain layout must survive an encode/decode.
void expect_same_content(const core::Model& a, const core::Model& b, const std::string& what) {
  EXPECT_EQ(a.version, b.version) << what;
  EXPECT_EQ(a.db_name, b.db_name) << what;
  EXPECT_EQ(a.palette_name, b.palette_name) << what;
  EXPECT_EQ(a.scene_name, b.scene_name) << what;
  EXPECT_EQ(a.first_index, b.first_index) << what;
  EXPECT_EQ(a.last_index, b.last_index) << what;
  EXPECT_EQ(a.palette, b.palette) << what;
  EXPECT_EQ(a.shade, b.shade) << what;
  ASSERT_EQ(a.material.has_value(), b.material.has_value()) << what;
  if (a.material) {
    EXPECT_EQ(a.material->count, b.material->count) << what;
    EXPECT_EQ(a.material->unknown, b.material->unknown) << what;
    EXPECT_EQ(a.material->table, b.material->table) << what;
  }
  EXPECT_EQ(a.frames, b.frames) << what;
  ASSERT_EQ(a.objects.size(), b.objects.size()) << what;
  for (size_t o = 0; o < a.objects.size(); ++o) {
    const auto &oa = a.objects[o], &ob = b.objects[o];
    EXPECT_EQ(oa.name, ob.name) << what;
    ASSERT_EQ(oa.lods.size(), ob.lods.size()) << what << " object " << o;
    for (size_t l = 0; l < oa.lods.size(); ++l) {
      EXPECT_EQ(oa.lods[l].units_per_voxel, ob.lods[l].units_per_voxel) << what;
      EXPECT_EQ(voxels_of(oa.lods[l]), voxels_of(ob.lods[l])) << what << " object " << o << " lod " << l;
      EXPECT_TRUE(ob.lods[l].fills_bbox()) << what;
      EXPECT_EQ(ob.lods[l].chains_drawn_by_engine(), ob.lods[l].chains.size())
          << what << ": the game would skip groups (engine-details §7)";
    }
    ASSERT_EQ(oa.has_animation, ob.has_animation) << what;
    if (oa.has_animation) {
      EXPECT_EQ(oa.anim.flags, ob.anim.flags) << what;
      EXPECT_EQ(oa.anim.location, ob.anim.location) << what;
      EXPECT_EQ(oa.anim.matrix, ob.anim.matrix) << what;
    }
  }
}


#define REQUIRE_SMAC() \
  if (test::smac_dir().empty()) GTEST_SKIP() << "no real game files (set CVRSPLAT_SMAC or ../shared/testdata/smac)"

core::Model with_voxels(const std::vector<std::array<int, 3>>& pos, float version = 10.1f) {
  core::Model m;
  m.version = version;
  core::Object o;
  o.name = "o";
  core::LodBlock b;
  b.units_per_voxel = 2.f;
  for (size_t i = 0; i < pos.size(); ++i) {
    b.voxels.x.push_back(int16_t(pos[i][0]));
    b.voxels.y.push_back(int16_t(pos[i][1]));
    b.voxels.z.push_back(int16_t(pos[i][2]));
    b.voxels.normal.push_back(uint16_t((i * 37) % 2048));
    b.voxels.colour.push_back(uint8_t(10 + i % 200));
  }
  o.lods.push_back(b);
  m.objects.push_back(o);
  return m;
}

}  // namespace

TEST(CvrWrite, GoldenInputsRoundTrip) {
  for (const auto& g : test::golden_inputs()) {
    const core::Model d = decode(encode(g.model));
    expect_same_content(g.model, d, g.file);
  }
}

TEST(CvrWrite, CommittedGoldenInputsAreWhatTheEncoderWrites) {
  for (const auto& g : test::golden_inputs()) {
    const std::string path = test::source_dir() + "/golden/inputs/" + g.file;
    std::ifstream f(path, std::ios::binary);
    ASSERT_TRUE(f) << path << " is missing";
    const std::vector<uint8_t> committed{std::istreambuf_iterator<char>(f), {}};
    EXPECT_TRUE(committed == encode(g.model))
        << path << " differs from what the encoder writes now; run make_golden_inputs golden/inputs";
  }
}

TEST(CvrWrite, LayoutOfOnePlainChain) {
  // Three voxels in a row: one plain chain, flag 8, a STOP, 5 padding bytes.
  core::Model m = with_voxels({{0, 0, 0}, {1, 0, 0}, {2, 1, 0}});
  const auto bytes = encode(m);
  auto tree = core::chunk_tree(bytes);
  ASSERT_TRUE(tree.ok());
  const core::ChunkNode* vo = nullptr;
  for (const auto& n : *tree) if (n.tag == core::kTagVoxelObject) vo = &n;
  ASSERT_NE(vo, nullptr);
  EXPECT_EQ(vo->size, 8u + 0x2A + 4 * 3 + 5);
  const uint8_t* h = bytes.data() + vo->offset + 8;
  auto u32 = [&](int off) { return uint32_t(h[off]) | h[off + 1] << 8 | h[off + 2] << 16 | uint32_t(h[off + 3]) << 24; };
  EXPECT_EQ(u32(0x00), core::kFlagStop);
  EXPECT_EQ(u32(0x04), 0x2Au + 12 + 5);
  EXPECT_EQ(u32(0x0C), u32(0x04));
  EXPECT_EQ(u32(0x10), u32(0x04) - 1);
  EXPECT_EQ(u32(0x26), 4u);  // entries including the STOP (§1.3)
  const uint8_t* stop = h + 0x2A + 9;
  EXPECT_EQ(stop[0] >> 3, core::kDirStop);
  EXPECT_EQ(stop[1], h[0x2A + 7]);  // the STOP repeats the last normal and colour
  EXPECT_EQ(stop[2], h[0x2A + 8]);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(stop[3 + i], 0);
}

TEST(CvrWrite, Version10HasNoStopEntries) {
  core::Model m = with_voxels({{0, 0, 0}, {1, 1, 1}, {5, 5, 5}, {6, 5, 5}, {7, 5, 5}}, 10.0f);
  const core::Model d = decode(encode(m));
  ASSERT_EQ(d.objects.size(), 1u);
  const auto& b = d.objects[0].lods[0];
  EXPECT_EQ(b.flags & core::kFlagStop, 0u);
  EXPECT_TRUE(b.jump_groups());
  for (const auto& c : b.chains) EXPECT_EQ(c.entries, c.count);
  EXPECT_EQ(voxels_of(b), voxels_of(m.objects[0].lods[0]));
}

TEST(CvrWrite, EmptyBlockAndObjectWithoutGeometry) {
  core::Model m = with_voxels({});
  core::Object bare;
  bare.name = "no geometry";
  bare.has_animation = true;
  m.frames = 2;
  bare.anim.flags = {0, 0x80};
  bare.anim.location = {core::Vec3f{1, 2, 3}, core::Vec3f{4, 5, 6}};
  bare.anim.matrix.assign(2, core::Mat3f{1, 0, 0, 0, 1, 0, 0, 0, 1});
  m.objects.push_back(bare);
  const core::Model d = decode(encode(m));
  ASSERT_EQ(d.objects.size(), 2u);
  ASSERT_EQ(d.objects[0].lods.size(), 1u);
  EXPECT_EQ(d.objects[0].lods[0].voxels.size(), 0u);
  EXPECT_EQ(d.objects[0].lods[0].declared_count, 1u);  // the STOP alone
  EXPECT_TRUE(d.objects[1].lods.empty());
  EXPECT_EQ(d.objects[1].anim.flags, bare.anim.flags);
  EXPECT_EQ(d.objects[1].anim.location, bare.anim.location);
}

TEST(CvrWrite, PlannedWalksAreConnectedAndCoverEveryVoxelOnce) {
  std::vector<int16_t> x, y, z;
  for (int i = 0; i < 3000; ++i) {  // a scattered cloud with repeats
    const unsigned h = unsigned(i) * 2654435761u;
    x.push_back(int16_t(h % 17));
    y.push_back(int16_t((h >> 8) % 13));
    z.push_back(int16_t((h >> 16) % 11));
  }
  for (int bridge : {0, 12}) {
  const auto plan = core::plan_chains(x, y, z, bridge);
  std::vector<uint32_t> sorted = plan.order;
  std::sort(sorted.begin(), sorted.end());
  if (bridge == 0) {
    for (uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  } else {  // every voxel at least once; repeats only bridge
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    ASSERT_EQ(sorted.size(), x.size());
  }
  size_t at = 0;
  for (size_t w = 0; w < plan.walk_sizes.size(); ++w) {
    if (w > 0) {
      EXPECT_LE(plan.walk_sizes[w - 1], plan.walk_sizes[w]);  // longest last
    }
    for (uint32_t k = 1; k < plan.walk_sizes[w]; ++k) {
      const uint32_t a = plan.order[at + k - 1], b = plan.order[at + k];
      const int dx = std::abs(x[a] - x[b]), dy = std::abs(y[a] - y[b]), dz = std::abs(z[a] - z[b]);
      EXPECT_TRUE(std::max({dx, dy, dz}) == 1) << "walk step is not a 26-neighbour move";
    }
    at += plan.walk_sizes[w];
  }
  EXPECT_EQ(at, plan.order.size());
  }
}

TEST(CvrWrite, GroupCountRuleLongestGroupLast) {
  // A long line plus four isolated voxels: the real files' +0x26 (voxel count)
  // already lets the game reach every group when the longest comes last.
  std::vector<std::array<int, 3>> pos;
  for (int i = 0; i < 20; ++i) pos.push_back({i, 0, 0});
  for (int i = 0; i < 4; ++i) pos.push_back({i * 3, 10, 0});
  core::WriteStats st;
  const core::Model d = decode(encode(with_voxels(pos), {}, &st));
  const auto& b = d.objects[0].lods[0];
  ASSERT_EQ(b.chains.size(), 5u);
  EXPECT_EQ(b.chains.back().count, 20u);
  EXPECT_EQ(b.declared_count, 24u);
  EXPECT_FALSE(st.blocks[0].count_raised);
  EXPECT_EQ(st.blocks[0].groups, 5u);
  EXPECT_EQ(b.chains_drawn_by_engine(), b.chains.size());
}

TEST(CvrWrite, GroupCountRuleManyShortGroups) {
  // Only isolated voxels: no order satisfies the rule with +0x26 = voxels, so
  // the writer declares every entry and the game draws every group.
  std::vector<std::array<int, 3>> pos;
  for (int i = 0; i < 30; ++i) pos.push_back({i * 2, 0, 0});
  core::WriteStats st;
  const core::Model d = decode(encode(with_voxels(pos), {}, &st));
  const auto& b = d.objects[0].lods[0];
  EXPECT_EQ(b.chains.size(), 30u);
  EXPECT_TRUE(st.blocks[0].count_raised);
  EXPECT_EQ(b.declared_count, 60u);
  EXPECT_EQ(b.chains_drawn_by_engine(), b.chains.size());
  // The same block with the real files' count would lose its second half.
  core::LodBlock as_real = b;
  as_real.declared_count = 30;
  EXPECT_LT(as_real.chains_drawn_by_engine(), b.chains.size());
}

TEST(CvrWrite, LodChainLinksAndScale) {
  core::Model m;
  for (const auto& g : test::golden_inputs()) {
    if (g.file == "sphere_lods.cvr") m = g.model;
  }
  const auto bytes = encode(m);
  const core::Model d = decode(bytes);
  ASSERT_EQ(d.objects.size(), 1u);
  const auto& lods = d.objects[0].lods;
  ASSERT_EQ(lods.size(), 5u);
  uint32_t payload = lods[0].size;
  for (size_t l = 0; l < lods.size(); ++l) {
    const bool last = l + 1 == lods.size();
    EXPECT_EQ((lods[l].flags & core::kFlagNextLod) != 0, !last);
    if (l > 0) {
      EXPECT_NEAR(lods[l].units_per_voxel / lods[l - 1].units_per_voxel, 1.3f, 1e-5);
      EXPECT_EQ(lods[l].file_offset - lods[l - 1].file_offset, lods[l - 1].next_offset);
      EXPECT_EQ(lods[l].size, payload - lods[l - 1].next_offset);
      payload = lods[l].size;
      // bbox x upp stays about the same (cvr-format §1.3)
      const float w0 = lods[0].bbox_extent[0] * lods[0].units_per_voxel;
      EXPECT_NEAR(lods[l].bbox_extent[0] * lods[l].units_per_voxel, w0, 0.15f * w0);
      EXPECT_LT(lods[l].voxels.size(), lods[l - 1].voxels.size());
    }
    EXPECT_EQ(lods[l].last_byte + 1, last ? lods[l].size : lods[l].next_offset);
  }
}

// A model the format cannot hold is refused with kind format, naming the object.
void expect_refused(const core::Model& m, const core::WriteOptions& options = {}) {
  auto bytes = core::write_cvr(m, options);
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.error().kind, core::ErrorKind::format) << bytes.error().to_string();
  EXPECT_EQ(bytes.error().chunk_path, "OBJECT_CONTAINER[0]") << bytes.error().to_string();
}

TEST(CvrWrite, Errors) {
  expect_refused(with_voxels({{32767, 0, 0}}));  // start leaves int16
  core::Model bad_normal = with_voxels({{0, 0, 0}});
  bad_normal.objects[0].lods[0].voxels.normal[0] = 2048;
  expect_refused(bad_normal);
  core::Model short_anim = with_voxels({{0, 0, 0}});
  short_anim.frames = 3;
  short_anim.objects[0].has_animation = true;
  short_anim.objects[0].anim.flags = {0};
  expect_refused(short_anim);
  core::Model bad_walk = decode(encode(with_voxels({{0, 0, 0}, {1, 0, 0}})));
  bad_walk.objects[0].lods[0].voxels.x[1] = 5;
  core::WriteOptions keep;
  keep.keep_chains = true;
  expect_refused(bad_walk, keep);
}

TEST(CvrWrite, RealFilesKeepChainsByteForByte) {
  REQUIRE_SMAC();
  size_t files = 0;
  for (const auto& path : test::smac_cvr_files()) {
    auto bytes = core::read_file_bytes(path);
    ASSERT_TRUE(bytes.ok());
    auto m = core::read_cvr(*bytes, path);
    ASSERT_TRUE(m.ok()) << m.error().to_string();
    core::WriteOptions keep;
    keep.keep_chains = true;
    auto out = core::write_cvr(*m, keep);
    ASSERT_TRUE(out.ok()) << path << ": " << out.error().to_string();
    EXPECT_TRUE(*out == *bytes) << path << " is not re-created byte for byte";
    ++files;
  }
  EXPECT_EQ(files, 100u);
}

TEST(CvrWrite, RealFilesReencodeToTheSameVoxels) {
  REQUIRE_SMAC();
  size_t files_with_repeats = 0, repeats = 0, groups_in = 0, groups_out = 0;
  for (const auto& path : test::smac_cvr_files()) {
    auto m = core::load_cvr(path);
    ASSERT_TRUE(m.ok()) << m.error().to_string();
    const core::Model d = decode(encode(*m));
    ASSERT_EQ(d.objects.size(), m->objects.size()) << path;
    size_t file_repeats = 0;
    for (size_t o = 0; o < d.objects.size(); ++o) {
      ASSERT_EQ(d.objects[o].lods.size(), m->objects[o].lods.size()) << path;
      for (size_t l = 0; l < d.objects[o].lods.size(); ++l) {
        const auto& in = m->objects[o].lods[l];
        const auto& out = d.objects[o].lods[l];
        const auto vin = voxels_of(in), vout = voxels_of(out);
        const std::set<Vox> sin(vin.begin(), vin.end()), sout(vout.begin(), vout.end());
        EXPECT_EQ(sin, sout) << path << " object " << o << " lod " << l;
        EXPECT_EQ(vin, vout) << path << ": repeats are kept as separate walk nodes";
        std::set<std::tuple<int, int, int>> pos;
        for (const auto& v : vin) pos.emplace(std::get<0>(v), std::get<1>(v), std::get<2>(v));
        file_repeats += vin.size() - pos.size();
        // A repeated position always has the same normal and colour.
        EXPECT_EQ(sin.size(), pos.size()) << path;
        EXPECT_EQ(out.chains_drawn_by_engine(), out.chains.size()) << path;
        groups_in += in.jump_groups() ? in.chains.size() : 1;
        groups_out += out.jump_groups() ? out.chains.size() : 1;
      }
    }
    repeats += file_repeats;
    files_with_repeats += file_repeats > 0;
    expect_same_content(*m, d, path);
  }
  EXPECT_EQ(files_with_repeats, 74u);
  EXPECT_EQ(repeats, 2549u);
  std::printf("chains in the real files: %zu; after re-encoding: %zu\n", groups_in, groups_out);
}

TEST(CvrWrite, RealFilesBridgedKeepTheirDistinctVoxelsWithFewerGroups) {
  REQUIRE_SMAC();
  size_t chains_real = 0, chains_plain = 0, chains_bridged = 0, repeats = 0;
  core::WriteOptions bridged;
  bridged.bridge_steps = 12;
  for (const auto& path : test::smac_cvr_files()) {
    auto m = core::load_cvr(path);
    ASSERT_TRUE(m.ok()) << m.error().to_string();
    core::WriteStats plain_st, st;
    encode(*m, {}, &plain_st);
    const core::Model d = decode(encode(*m, bridged, &st));
    for (const auto& b : plain_st.blocks) chains_plain += std::max<size_t>(b.groups, 1);
    for (const auto& b : st.blocks) {
      chains_bridged += std::max<size_t>(b.groups, 1);
      repeats += b.repeats;
    }
    for (size_t o = 0; o < d.objects.size(); ++o)
      for (size_t l = 0; l < d.objects[o].lods.size(); ++l) {
        const auto& in = m->objects[o].lods[l];
        chains_real += in.jump_groups() ? in.chains.size() : 1;
        const auto vin = voxels_of(in), vout = voxels_of(d.objects[o].lods[l]);
        EXPECT_EQ(std::set<Vox>(vin.begin(), vin.end()), std::set<Vox>(vout.begin(), vout.end())) << path;
        EXPECT_EQ(d.objects[o].lods[l].chains_drawn_by_engine(), d.objects[o].lods[l].chains.size()) << path;
      }
  }
  EXPECT_LT(chains_bridged * 2, chains_plain);
  std::printf("chains: real files %zu, re-encoded %zu, bridged %zu (%zu voxels plotted again)\n", chains_real,
              chains_plain, chains_bridged, repeats);
}
