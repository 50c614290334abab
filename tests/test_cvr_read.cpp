// Byte-array fixtures for the decoder: each chunk kind, jump groups, LOD
// chains, STOP, every documented error, and a truncation sweep.
#include <gtest/gtest.h>

#include "core/chunks.h"
#include "core/cvr_read.h"
#include "tests/testutil.h"

using namespace cvrsplat;
using test::Bytes;
using test::cat;
using test::chunk;

namespace {

std::vector<uint8_t> entry(int dir, int normal, int colour) {
  return {uint8_t(dir << 3 | (normal >> 8)), uint8_t(normal & 0xff), uint8_t(colour)};
}

struct BlockSpec {
  uint32_t flags = core::kFlagStop;
  float upp = 2.0f;
  core::Vec3s extent{1, 1, 1}, min{0, 0, 0}, start{0, 0, 0};
  uint32_t count = 0;
  std::vector<uint8_t> body;  // entries or jump groups
  uint32_t next = 0;          // +0x0C when flag 1
};

// One LOD block: 42-byte header, body, 5 padding bytes (§1.3). `tail` is the
// number of bytes of the payload that follow this block (for +0x04).
std::vector<uint8_t> block(const BlockSpec& s, uint32_t tail = 0) {
  const uint32_t len = core::kVoxelHeaderSize + uint32_t(s.body.size()) + core::kBlockPadding;
  Bytes b;
  b.u32(s.flags).u32(len + tail).f32(s.upp).u32((s.flags & 1) ? len : 4).u32(len - 1);
  for (auto v : s.extent) b.i16(v);
  for (auto v : s.min) b.i16(v);
  for (auto v : s.start) b.i16(v);
  b.u32(s.count).raw(s.body).zeros(core::kBlockPadding);
  return b.b;
}

std::vector<uint8_t> jump_group(core::Vec3s g, core::Vec3s min, core::Vec3s ext, core::Vec3s off,
                                const std::vector<uint8_t>& entries, uint32_t jflags = 0) {
  Bytes b;
  for (auto v : g) b.i16(v);
  for (auto v : min) b.i16(v);
  for (auto v : ext) b.i16(v);
  for (auto v : off) b.i16(v);
  b.u32(uint32_t(entries.size() / 3)).u32(jflags).raw(entries);
  return b.b;
}

std::vector<uint8_t> palette_container(bool material) {
  Bytes pd;
  pd.u8(10).u8(245);
  for (int i = 0; i < 256; ++i) pd.u8(uint8_t(i)).u8(uint8_t(255 - i)).u8(uint8_t(i / 2));
  for (int l = 0; l < 24; ++l)
    for (int c = 0; c < 256; ++c) pd.u8(uint8_t((l * 7 + c) & 0xff));
  std::vector<uint8_t> kids = cat({chunk(core::kTagPaletteName, Bytes().str("pal").b),
                                   chunk(core::kTagPaletteData, pd.b)});
  if (material) {
    Bytes mt;
    mt.u16(236).u16(7);
    for (int i = 0; i < 24 * 256; ++i) mt.u16(uint16_t(i & 0x7fff));
    kids = cat({kids, chunk(core::kTagMaterial, mt.b)});
  }
  return chunk(core::kTagPaletteContainer, kids);
}

std::vector<uint8_t> animation(uint32_t frames, uint8_t hide_frame = 0xff) {
  Bytes fl, loc, mat;
  for (uint32_t f = 0; f < frames; ++f) {
    fl.u8(f == hide_frame ? 0x80 : 0);
    loc.f32(float(f)).f32(2.f * f).f32(0.f);
    for (int i = 0; i < 9; ++i) mat.f32(i % 4 == 0 ? 1.f : 0.f);
  }
  return chunk(core::kTagAnimationContainer,
               cat({chunk(core::kTagObjectFlag, fl.b), chunk(core::kTagObjectLocation, loc.b),
                    chunk(core::kTagObjectMatrix, mat.b)}));
}

std::vector<uint8_t> object(const std::string& name, const std::vector<uint8_t>& voxel_payload,
                            uint32_t frames, std::vector<uint8_t> extra_geometry = {}) {
  std::vector<uint8_t> geo;
  if (!voxel_payload.empty())
    geo = chunk(core::kTagGeometryContainer,
                cat({extra_geometry, chunk(core::kTagVoxelObject, voxel_payload)}));
  return chunk(core::kTagObjectContainer,
               cat({chunk(core::kTagObjectName, Bytes().str(name).b), geo, animation(frames, 1)}));
}

std::vector<uint8_t> file(const std::vector<std::vector<uint8_t>>& objects, uint32_t frames = 2,
                          bool material = false, std::vector<uint8_t> extra = {}) {
  std::vector<uint8_t> objs;
  for (const auto& o : objects) objs = cat({objs, o});
  auto scene = chunk(core::kTagSceneContainer,
                     cat({chunk(core::kTagSceneName, Bytes().str("scene").b),
                          chunk(core::kTagObjectCounter, Bytes().u32(uint32_t(objects.size())).b),
                          chunk(core::kTagFrameCounter, Bytes().u32(frames).b), objs}));
  return chunk(core::kTagFile, cat({chunk(core::kTagVersion, Bytes().f32(10.1f).b),
                                    chunk(core::kTagDbName, Bytes().str("db.max").b),
                                    palette_container(material), extra, scene}));
}

// Three voxels then STOP: +c0, +c0, +c1 from (5, 5, 5). Direction codes per §2:
// (1,0,0) is dd = 22 → d = 21; (0,1,0) is dd = 16 → d = 15.
std::vector<uint8_t> simple_chain() {
  BlockSpec s;
  s.extent = {2, 2, 1};
  s.min = {6, 5, 5};
  s.start = {5, 5, 5};
  s.count = 4;  // flag 8 without jumps: entries including the STOP
  s.body = cat({entry(21, 1207, 72), entry(21, 5, 6), entry(15, 2047, 255), entry(26, 2047, 255)});
  // Bounding box: x 6..7, y 5..6, z 5.
  return block(s);
}

core::Model decode_ok(const std::vector<uint8_t>& bytes) {
  auto m = core::read_cvr(bytes, "fixture");
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().to_string());
  return m.ok() ? std::move(m).value() : core::Model{};
}

// Every fixture below breaks the bytes, so each error is of kind format; the
// message text only tells which check fired.
core::Error decode_err(const std::vector<uint8_t>& bytes) {
  auto m = core::read_cvr(bytes, "fixture");
  EXPECT_FALSE(m.ok());
  if (m.ok()) return core::Error{};
  EXPECT_EQ(m.error().kind, core::ErrorKind::format) << m.error().to_string();
  return m.error();
}

}  // namespace

TEST(CvrRead, DirectionTableIsTheNeighbourhoodInFileOrder) {
  const auto& s = core::direction_steps();
  EXPECT_EQ(s[0].dx, -1); EXPECT_EQ(s[0].dy, -1); EXPECT_EQ(s[0].dz, -1);
  EXPECT_EQ(s[21].dx, 1); EXPECT_EQ(s[21].dy, 0); EXPECT_EQ(s[21].dz, 0);
  EXPECT_EQ(s[15].dx, 0); EXPECT_EQ(s[15].dy, 1); EXPECT_EQ(s[15].dz, 0);
  EXPECT_EQ(s[25].dx, 1); EXPECT_EQ(s[25].dy, 1); EXPECT_EQ(s[25].dz, 1);
  for (const auto& d : s) EXPECT_FALSE(d.dx == 0 && d.dy == 0 && d.dz == 0);
}

TEST(CvrRead, NormalTableUsesTheCorrectedAxes) {
  const auto& n = core::normal_table();
  // n = 0: m = 88, A2 = 0 → the pole (0, 0, 1).
  EXPECT_NEAR(n[0][2], 1.f, 1e-6);
  // n = 89 + 88 = 177 → A2 = 2... pick n with A2 = 23, A1 = 88: m = 23*89 + 0 → n = 1959.
  EXPECT_NEAR(n[1959][2], 0.f, 1e-6);  // horizontal
  EXPECT_NEAR(n[1959][0], 1.f, 1e-6);  // φ = 88·2π/88 = 2π → +c0
  // A1 = 22 (φ = 90°) at the equator: m % 89 = 66 → n = 23*89 + 66 − 88 = 2025; c1 = −sin φ = −1.
  EXPECT_NEAR(n[2025][1], -1.f, 1e-6);
  for (const auto& v : n) EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1.f, 1e-5);
}

TEST(CvrRead, PlainChainMovesThenPlotsAndSkipsStop) {
  const auto m = decode_ok(file({object("obj", simple_chain(), 2)}));
  EXPECT_FLOAT_EQ(m.version, 10.1f);
  EXPECT_EQ(m.db_name, "db.max");
  EXPECT_EQ(m.palette_name, "pal");
  EXPECT_EQ(m.scene_name, "scene");
  EXPECT_EQ(m.first_index, 10);
  EXPECT_EQ(m.last_index, 245);
  EXPECT_EQ(m.palette[3][1], 252);
  EXPECT_EQ(m.shade_at(2, 5), (2 * 7 + 5) & 0xff);
  EXPECT_FALSE(m.material.has_value());
  EXPECT_EQ(m.declared_objects, 1u);
  EXPECT_EQ(m.frames, 2u);
  ASSERT_EQ(m.objects.size(), 1u);
  const auto& o = m.objects[0];
  EXPECT_EQ(o.name, "obj");
  ASSERT_EQ(o.lods.size(), 1u);
  const auto& b = o.lods[0];
  EXPECT_EQ(b.flags, core::kFlagStop);
  EXPECT_FLOAT_EQ(b.units_per_voxel, 2.f);
  ASSERT_EQ(b.voxels.size(), 3u);
  EXPECT_EQ(b.voxels.x, (core::PodArray<int16_t>{6, 7, 7}));
  EXPECT_EQ(b.voxels.y, (core::PodArray<int16_t>{5, 5, 6}));
  EXPECT_EQ(b.voxels.z, (core::PodArray<int16_t>{5, 5, 5}));
  EXPECT_EQ(b.voxels.normal, (core::PodArray<uint16_t>{1207, 5, 2047}));
  EXPECT_EQ(b.voxels.colour, (core::PodArray<uint8_t>{72, 6, 255}));
  EXPECT_EQ(b.voxels.dir, (core::PodArray<uint8_t>{21, 21, 15}));
  ASSERT_EQ(b.chains.size(), 1u);
  EXPECT_EQ(b.chains[0].entries, 4u);
  EXPECT_EQ(b.chains[0].count, 3u);
  EXPECT_TRUE(b.fills_bbox());
  // Animation: exactly sized by the frame count; frame 1 hidden.
  EXPECT_EQ(o.anim.flags, (core::PodArray<uint8_t>{0, 0x80}));
  EXPECT_FLOAT_EQ(o.anim.location[1][1], 2.f);
  EXPECT_FLOAT_EQ(o.anim.matrix[1][4], 1.f);
}

// Fuzz finding: a FRAME_COUNTER of 0 with (empty) LOCATION and MATRIX
// chunks took data() of the empty tracks to copy 0 values (UBSan).
TEST(CvrRead, ZeroFramesGiveEmptyTracks) {
  const auto m = decode_ok(file({object("o", simple_chain(), 0)}, 0));
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.frames, 0u);
  EXPECT_TRUE(m.objects[0].has_animation);
  EXPECT_TRUE(m.objects[0].anim.flags.empty());
  EXPECT_TRUE(m.objects[0].anim.location.empty());
  EXPECT_TRUE(m.objects[0].anim.matrix.empty());
}

TEST(CvrRead, MaterialKeepsItsPrefix) {
  const auto m = decode_ok(file({object("obj", simple_chain(), 1)}, 1, true));
  ASSERT_TRUE(m.material.has_value());
  EXPECT_EQ(m.material->count, 236);
  EXPECT_EQ(m.material->unknown, 7);
  EXPECT_EQ(m.material->table[300], 300);
}

TEST(CvrRead, JumpGroupsStartAtOriginPlusOffset) {
  BlockSpec s;
  s.flags = core::kFlagJumpGroups | core::kFlagStop;
  s.extent = {12, 1, 1};
  s.min = {0, 0, 0};
  s.start = {-1, 0, 0};
  // Group 1: G = (0,0,0), start offset (-1,0,0): plots (0,0,0), (1,0,0).
  // Group 2: G = (10,0,0), offset (0,0,0): plots (11,0,0).
  s.body = cat({jump_group({0, 0, 0}, {0, 0, 0}, {2, 1, 1}, {-1, 0, 0},
                           cat({entry(21, 1, 1), entry(21, 2, 2), entry(26, 2, 2)})),
                jump_group({10, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 0, 0},
                           cat({entry(21, 3, 3), entry(26, 3, 3)}))});
  s.count = 3;  // real voxels (§1.3)
  const auto m = decode_ok(file({object("j", block(s), 1)}, 1));
  const auto& b = m.objects[0].lods[0];
  ASSERT_EQ(b.chains.size(), 2u);
  EXPECT_EQ(b.voxels.x, (core::PodArray<int16_t>{0, 1, 11}));
  EXPECT_EQ(b.chains[1].start, (core::Vec3s{10, 0, 0}));
  EXPECT_EQ(b.chains[1].first, 2u);
  EXPECT_EQ(b.chains[1].count, 1u);
  EXPECT_EQ(b.chains[0].entries, 3u);
  EXPECT_TRUE(b.fills_bbox());  // extent 12 declared, voxels span x 0..11
}

TEST(CvrRead, EngineGroupCountRuleCutsShortGroups) {
  // engine-details §7: groups are drawn while the running sum of drawn entry
  // counts is below +0x26. Three groups of 2 entries, header count 3 (real
  // voxels): the third group is never reached (2 + 2 ≥ 3).
  BlockSpec s;
  s.flags = core::kFlagJumpGroups | core::kFlagStop;
  s.extent = {3, 1, 1};
  s.start = {-1, 0, 0};
  for (int g = 0; g < 3; ++g)
    s.body = cat({s.body, jump_group({int16_t(g), 0, 0}, {0, 0, 0}, {1, 1, 1}, {-1, 0, 0},
                                     cat({entry(21, 1, 1), entry(26, 1, 1)}))});
  s.count = 3;
  const auto m = decode_ok(file({object("j", block(s), 1)}, 1));
  const auto& b = m.objects[0].lods[0];
  EXPECT_EQ(b.chains.size(), 3u);
  EXPECT_EQ(b.voxels.size(), 3u);
  EXPECT_TRUE(b.fills_bbox());
  EXPECT_EQ(b.chains_drawn_by_engine(), 2u);
}

TEST(CvrRead, LodChainFollowsFlag1AndOffset) {
  BlockSpec fine;
  fine.flags = core::kFlagNextLod | core::kFlagStop;
  fine.extent = {2, 1, 1};
  fine.start = {-1, 0, 0};
  fine.count = 3;
  fine.body = cat({entry(21, 0, 0), entry(21, 0, 0), entry(26, 0, 0)});
  BlockSpec coarse;
  coarse.upp = 2.6f;
  coarse.start = {-1, 0, 0};
  coarse.count = 2;
  coarse.body = cat({entry(21, 9, 9), entry(26, 9, 9)});
  const auto second = block(coarse);
  const auto payload = cat({block(fine, uint32_t(second.size())), second});
  const auto m = decode_ok(file({object("lod", payload, 1)}, 1));
  const auto& lods = m.objects[0].lods;
  ASSERT_EQ(lods.size(), 2u);
  EXPECT_EQ(lods[0].voxels.size(), 2u);
  EXPECT_EQ(lods[1].voxels.size(), 1u);
  EXPECT_FLOAT_EQ(lods[1].units_per_voxel, 2.6f);
  EXPECT_EQ(lods[0].size, payload.size());
  EXPECT_TRUE(lods[0].fills_bbox());
  EXPECT_TRUE(lods[1].fills_bbox());
}

TEST(CvrRead, ObjectWithoutGeometryAndUnknownChunks) {
  const auto unknown = chunk(0x0badf00d, {1, 2, 3});
  const auto hint = chunk(core::kTagAllocHint, Bytes().u32(1000).b);
  const auto m = decode_ok(file({object("empty", {}, 1), object("hinted", simple_chain(), 1, hint)}, 1,
                                false, unknown));
  ASSERT_EQ(m.objects.size(), 2u);
  EXPECT_TRUE(m.objects[0].lods.empty());
  EXPECT_EQ(m.objects[1].lods[0].voxels.size(), 3u);
  ASSERT_EQ(m.unknown_chunks.size(), 1u);
  EXPECT_EQ(m.unknown_chunks[0].tag, 0x0badf00du);
  EXPECT_EQ(m.unknown_chunks[0].size, 11u);
}

TEST(CvrRead, ChunkTreeListsEveryChunkWithDepth) {
  const auto bytes = file({object("obj", simple_chain(), 2)});
  auto tree = core::chunk_tree(bytes);
  ASSERT_TRUE(tree.ok());
  ASSERT_GT(tree->size(), 10u);
  EXPECT_EQ((*tree)[0].tag, core::kTagFile);
  EXPECT_EQ((*tree)[0].depth, 0);
  EXPECT_EQ((*tree)[0].size, bytes.size());
  bool saw_voxels = false;
  for (const auto& n : *tree)
    if (n.tag == core::kTagVoxelObject) saw_voxels = n.depth == 4;
  EXPECT_TRUE(saw_voxels);
}

// ---- errors ---------------------------------------------------------------

TEST(CvrReadErrors, BadDirectionCodeNamesItsOffsetAndPath) {
  BlockSpec s;
  s.count = 2;
  s.body = cat({entry(21, 0, 0), entry(27, 0, 0)});
  const auto bytes = file({object("o", block(s), 1)}, 1);
  const auto e = decode_err(bytes);
  EXPECT_EQ(e.chunk_path, "FILE/SCENE_CONTAINER/OBJECT_CONTAINER[0]/GEOMETRY_CONTAINER/VOXEL_OBJECT");
  EXPECT_NE(e.message.find("direction code 27"), std::string::npos) << e.message;
  EXPECT_EQ(bytes[e.offset] >> 3, 27);
  EXPECT_EQ(e.file, "fixture");
}

TEST(CvrReadErrors, ChildPastParent) {
  auto bytes = file({object("o", simple_chain(), 1)}, 1);
  // Grow the VERSION chunk's size (at offset 12) past the FILE chunk.
  bytes[12] = 0xff;
  bytes[13] = 0xff;
  const auto e = decode_err(bytes);
  EXPECT_EQ(e.offset, 12u);
  EXPECT_NE(e.message.find("runs past its parent"), std::string::npos) << e.message;
}

TEST(CvrReadErrors, SizeUnderEight) {
  auto bytes = file({object("o", simple_chain(), 1)}, 1);
  bytes[12] = 4;
  const auto e = decode_err(bytes);
  EXPECT_NE(e.message.find("under 8"), std::string::npos) << e.message;
}

TEST(CvrReadErrors, PayloadSmallerThanItsFields) {
  const auto small_palette =
      chunk(core::kTagFile, chunk(core::kTagPaletteContainer, chunk(core::kTagPaletteData, {1, 2, 3})));
  const auto e = decode_err(small_palette);
  EXPECT_EQ(e.chunk_path, "FILE/PALETTE_CONTAINER/PALETTE_DATA");
  EXPECT_NE(e.message.find("at least 6914"), std::string::npos) << e.message;
}

TEST(CvrReadErrors, DataPastTheFileChunk) {
  auto bytes = file({object("o", simple_chain(), 1)}, 1);
  bytes.push_back(0);
  const auto e = decode_err(bytes);
  EXPECT_EQ(e.offset, bytes.size() - 1);
  EXPECT_NE(e.message.find("past the FILE chunk"), std::string::npos);
}

TEST(CvrReadErrors, NotACvrFile) {
  const auto e = decode_err({'R', 'I', 'F', 'F', 8, 0, 0, 0});
  EXPECT_NE(e.message.find("FILE tag"), std::string::npos);
}

TEST(CvrReadErrors, UnsupportedJumpFlagsAndSubBlocks) {
  BlockSpec s;
  s.flags = core::kFlagJumpGroups | core::kFlagStop;
  s.body = jump_group({0, 0, 0}, {0, 0, 0}, {1, 1, 1}, {-1, 0, 0}, cat({entry(21, 0, 0), entry(26, 0, 0)}), 1);
  EXPECT_NE(decode_err(file({object("o", block(s), 1)}, 1)).message.find("JumpFlags"), std::string::npos);
  BlockSpec t;
  t.flags = core::kFlagSubBlocks;
  t.count = 0;
  EXPECT_NE(decode_err(file({object("o", block(t), 1)}, 1)).message.find("flag 4"), std::string::npos);
}

TEST(CvrReadErrors, CountsClaimingMoreThanTheBytesHold) {
  BlockSpec s;
  s.count = 1000000;
  s.body = cat({entry(21, 0, 0)});
  EXPECT_NE(decode_err(file({object("o", block(s), 1)}, 1)).message.find("claims 1000000"), std::string::npos);
  BlockSpec g;
  g.flags = core::kFlagJumpGroups | core::kFlagStop;
  auto grp = jump_group({0, 0, 0}, {0, 0, 0}, {1, 1, 1}, {-1, 0, 0}, cat({entry(21, 0, 0), entry(26, 0, 0)}));
  grp[0x18] = 0xff;  // entry count low byte → 255 entries
  g.body = grp;
  EXPECT_NE(decode_err(file({object("o", block(g), 1)}, 1)).message.find("claims 255 entries"), std::string::npos);
  // Frame count larger than the animation chunks hold.
  auto bytes = file({object("o", simple_chain(), 1)}, 1);
  auto tree = core::chunk_tree(bytes);
  ASSERT_TRUE(tree.ok());
  for (const auto& n : *tree)
    if (n.tag == core::kTagFrameCounter) bytes[n.offset + 8] = 200;
  EXPECT_NE(decode_err(bytes).message.find("200 frames need"), std::string::npos);
}

TEST(CvrReadErrors, CoordinateOverflowIsAnErrorNotWrapped) {
  BlockSpec s;
  s.start = {32767, 0, 0};
  s.count = 1;
  s.body = entry(21, 0, 0);
  EXPECT_NE(decode_err(file({object("o", block(s), 1)}, 1)).message.find("overflows int16"), std::string::npos);
}

// A chain along the int16 edge is walked an entry at a time, each step
// checked, and decodes like any other.
TEST(CvrRead, ChainAlongTheInt16EdgeDecodes) {
  BlockSpec s;
  s.start = {32767, 0, -32768};
  s.count = 4;
  // +c1 (d 15), −c0 (dd 4 → d 4), +c0 (d 21), STOP.
  s.body = cat({entry(15, 1, 2), entry(4, 3, 4), entry(21, 5, 6), entry(26, 5, 6)});
  const auto m = decode_ok(file({object("o", block(s), 1)}, 1));
  ASSERT_EQ(m.objects.size(), 1u);
  const auto& v = m.objects[0].lods[0].voxels;
  EXPECT_EQ(v.x, (core::PodArray<int16_t>{32767, 32766, 32767}));
  EXPECT_EQ(v.y, (core::PodArray<int16_t>{1, 1, 1}));
  EXPECT_EQ(v.z, (core::PodArray<int16_t>{-32768, -32768, -32768}));
  EXPECT_EQ(v.normal, (core::PodArray<uint16_t>{1, 3, 5}));
  EXPECT_EQ(v.colour, (core::PodArray<uint8_t>{2, 4, 6}));
  EXPECT_EQ(v.dir, (core::PodArray<uint8_t>{15, 4, 21}));
}

TEST(CvrReadErrors, LodOffsetMustPointForward) {
  BlockSpec s;
  s.flags = core::kFlagNextLod;
  s.count = 1;
  s.body = entry(21, 0, 0);
  auto b = block(s);
  b[0x0C] = 0;  // next LOD offset 0
  EXPECT_NE(decode_err(file({object("o", b, 1)}, 1)).message.find("next LOD offset"), std::string::npos);
}

TEST(CvrReadErrors, TruncationSweepEveryPrefixIsACleanError) {
  BlockSpec s;
  s.flags = core::kFlagJumpGroups | core::kFlagStop;
  s.extent = {2, 1, 1};
  s.start = {-1, 0, 0};
  s.count = 2;
  s.body = jump_group({0, 0, 0}, {0, 0, 0}, {2, 1, 1}, {-1, 0, 0},
                      cat({entry(21, 1, 1), entry(21, 2, 2), entry(26, 2, 2)}));
  const auto full = file({object("o", block(s), 2), object("p", simple_chain(), 2)}, 2, true);
  ASSERT_TRUE(core::read_cvr(full).ok());
  for (size_t n = 0; n < full.size(); ++n) {
    std::vector<uint8_t> prefix(full.begin(), full.begin() + long(n));
    auto m = core::read_cvr(prefix);
    ASSERT_FALSE(m.ok()) << "prefix of " << n << " bytes decoded";
    EXPECT_LE(m.error().offset, full.size());
    EXPECT_EQ(m.error().kind, core::ErrorKind::format) << m.error().to_string();
    EXPECT_FALSE(m.error().message.empty());
    // A prefix whose FILE size is patched to the prefix length is also an error
    // or a clean decode of fewer chunks — never a crash.
    if (n >= 8) {
      prefix[4] = uint8_t(n & 0xff); prefix[5] = uint8_t(n >> 8 & 0xff);
      prefix[6] = uint8_t(n >> 16 & 0xff); prefix[7] = uint8_t(n >> 24);
      (void)core::read_cvr(prefix);
    }
  }
}
