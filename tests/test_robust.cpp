// Robustness of the decoder on real data: prefix sweeps,
// random corruptions, a large non-.cvr file, and the memory bound, asserted
// by counting every allocation rather than by timing.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/chunks.h"
#include "core/cvr_read.h"
#include "tests/alloc_counter.h"
#include "tests/testutil.h"

using namespace cvrsplat;
namespace fs = std::filesystem;

namespace {

struct Decoded {
  bool ok;
  uint64_t allocated;
};

Decoded decode_counting(const std::vector<uint8_t>& bytes) {
  const uint64_t before = test::allocated_bytes();
  auto m = core::read_cvr(bytes, "sweep");
  const uint64_t used = test::allocated_bytes() - before;
  return {m.ok(), used};
}

uint64_t bound(size_t bytes) { return core::kDecodeMemoryFactor * bytes + core::kDecodeMemorySlack; }

std::vector<uint8_t> real(const std::string& name) {
  const std::string p = test::find_ci(test::smac_dir(), name);
  auto b = core::read_file_bytes(p);
  EXPECT_TRUE(b.ok()) << name;
  return b.ok() ? std::move(b).value() : std::vector<uint8_t>{};
}

void set_u32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
}

#define REQUIRE_SMAC() \
  if (test::smac_dir().empty()) GTEST_SKIP() << "no real game files (set CVRSPLAT_SMAC or ../shared/testdata/smac)"

}  // namespace

// Every prefix of five real files of different kinds (jump groups, LOD chain
// with MATERIAL, 58 objects × 17 frames, an animation-only file, a plain
// chain): with the FILE size patched to the prefix length (so parsing goes
// past the header check) each ends as a clean error or decode, within the
// memory bound.
TEST(Robust, EveryPrefixOfFiveRealFiles) {
  REQUIRE_SMAC();
  for (const char* name : {"Apsid.cvr", "VLIGHTS.cvr", "VI.cvr", "ADROPER.cvr", "Vw00.cvr"}) {
    const auto full = real(name);
    ASSERT_FALSE(full.empty());
    size_t errors = 0, patched_ok = 0, tried = 0;
    for (size_t n = 0; n < full.size(); ++n) {
      if (n >= 256 && !test::in_sample(n)) continue;  // headers whole, the rest sampled (testutil.h)
      ++tried;
      std::vector<uint8_t> prefix(full.begin(), full.begin() + long(n));
      errors += !core::read_cvr(prefix).ok();  // as cut: the FILE size disagrees
      if (n < 8) continue;
      set_u32(prefix, 4, uint32_t(n));
      const auto d = decode_counting(prefix);
      patched_ok += d.ok;  // a cut exactly between FILE's children is a valid file
      ASSERT_LE(d.allocated, bound(n)) << name << " prefix " << n;
    }
    EXPECT_EQ(errors, tried) << name << ": a strict prefix never decodes";
    EXPECT_LE(patched_ok, 4u) << name << ": only cuts between FILE's children decode";
  }
}

// 10,000 random single-byte and 4-byte-field corruptions across all real files.
TEST(Robust, RandomCorruptionsOfAllRealFiles) {
  REQUIRE_SMAC();
  std::vector<std::vector<uint8_t>> files;
  for (const auto& path : test::smac_cvr_files()) files.push_back(*core::read_file_bytes(path));
  ASSERT_EQ(files.size(), 100u);
  std::mt19937_64 rng(12345);
  size_t ok = 0, failed = 0;
  for (int i = 0; i < 10000; ++i) {
    auto bytes = files[rng() % files.size()];
    const size_t at = rng() % bytes.size();
    if (i % 2 == 0) {
      bytes[at] = uint8_t(rng());
    } else {
      // A 4-byte field (size, count, offset) at a 4-aligned or random place,
      // set to a value from a small set of hostile ones.
      const uint32_t hostile[] = {0, 1, 7, 8, 0x7fffffff, 0xffffffff, 0x80000000, uint32_t(bytes.size()),
                                  uint32_t(rng())};
      const size_t pos = std::min(at, bytes.size() - 4);
      set_u32(bytes, pos, hostile[rng() % std::size(hostile)]);
    }
    const auto d = decode_counting(bytes);
    (d.ok ? ok : failed)++;
    ASSERT_LE(d.allocated, bound(bytes.size())) << "corruption " << i;
  }
  EXPECT_GT(failed, 0u);
  EXPECT_GT(ok, 0u);
  std::printf("corruptions: %zu decoded, %zu clean errors\n", ok, failed);
}

TEST(Robust, RealFilesStayWithinTheMemoryBound) {
  REQUIRE_SMAC();
  uint64_t worst = 0;
  for (const char* name : {"VI.cvr", "A.cvr", "VJT01.cvr", "VLIGHTS.cvr", "Asas.cvr"}) {
    const auto b = real(name);
    const auto d = decode_counting(b);
    ASSERT_TRUE(d.ok);
    ASSERT_LE(d.allocated, bound(b.size())) << name;
    worst = std::max(worst, d.allocated * 100 / b.size());
  }
  std::printf("worst real file: %.2f bytes allocated per input byte\n", double(worst) / 100);
}

// Hostile but well-formed shapes that maximise structures per input byte.
TEST(Robust, AdversarialShapesStayWithinTheMemoryBound) {
  using test::Bytes;
  using test::chunk;
  // 100,000 empty OBJECT_CONTAINERs, then 100,000 unknown chunks.
  for (uint32_t tag : {uint32_t(core::kTagObjectContainer), 0x12345678u}) {
    std::vector<uint8_t> kids;
    Bytes counter;
    counter.u32(100000);
    kids = chunk(core::kTagObjectCounter, counter.b);
    for (int i = 0; i < 100000; ++i) {
      const auto c = chunk(tag, {});
      kids.insert(kids.end(), c.begin(), c.end());
    }
    const auto file = chunk(core::kTagFile, chunk(core::kTagSceneContainer, kids));
    const auto d = decode_counting(file);
    EXPECT_TRUE(d.ok);
    EXPECT_LE(d.allocated, bound(file.size())) << std::hex << tag;
  }
}

// A 1 GiB file of random bytes fails after its first chunk header: 8 bytes read.
TEST(Robust, HugeRandomFileFailsAfterEightBytes) {
  const fs::path p = fs::path(test::binary_dir()) / "robust_1gib.bin";
  {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    std::mt19937 rng(7);
    for (int i = 0; i < 4096; ++i) out.put(char(rng()));
  }
  fs::resize_file(p, uint64_t(1) << 30);  // sparse: no 1 GiB written to disk
  const uint64_t before = test::allocated_bytes();
  core::ReadStats stats;
  auto m = core::load_cvr(p.string(), &stats);
  const uint64_t used = test::allocated_bytes() - before;
  fs::remove(p);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(stats.bytes_read, 8u);
  EXPECT_LT(used, 64u * 1024);
  EXPECT_EQ(m.error().kind, core::ErrorKind::format);
  EXPECT_NE(m.error().message.find("FILE tag"), std::string::npos) << m.error().to_string();
}

// A well-formed header claiming the file's size still reads everything, but
// a FILE size that disagrees with the file's length is caught from 8 bytes.
TEST(Robust, FileSizeMismatchIsCaughtFromTheHeader) {
  const fs::path p = fs::path(test::binary_dir()) / "robust_mismatch.cvr";
  {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    test::Bytes b;
    b.u32(core::kTagFile).u32(0x40000000).zeros(100);
    out.write(reinterpret_cast<const char*>(b.b.data()), long(b.b.size()));
  }
  core::ReadStats stats;
  auto m = core::load_cvr(p.string(), &stats);
  fs::remove(p);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(stats.bytes_read, 8u);
  EXPECT_EQ(m.error().kind, core::ErrorKind::format);
  EXPECT_EQ(m.error().chunk_path, "FILE");  // the offset of the size field is the contract (issue 15)
  EXPECT_EQ(m.error().offset, 4u);
  EXPECT_NE(m.error().message.find("claims"), std::string::npos);
}

// containers nested far deeper than the game's 5 levels.
// The chunk listing of `info` used to recurse once per level (15,000 levels
// overflowed the stack) and indent each line by its depth (quadratic text).

TEST(Robust, ChunkNestingDeeperThanTheCapIsAnErrorNamingIt) {
  const auto deep = test::nested_containers(core::kTagSceneContainer, 15000);
  const uint64_t before = test::allocated_bytes();
  auto tree = core::chunk_tree(deep, "deep");
  const uint64_t used = test::allocated_bytes() - before;
  ASSERT_FALSE(tree.ok());
  EXPECT_EQ(tree.error().kind, core::ErrorKind::limit);
  EXPECT_NE(tree.error().message.find(std::to_string(core::kMaxChunkDepth)), std::string::npos)
      << tree.error().to_string();
  EXPECT_LE(used, bound(deep.size()));
  // The decoder only descends into known containers: the inner ones are skipped as unknown.
  EXPECT_TRUE(core::read_cvr(deep).ok());

  // At the cap everything is listed: FILE plus 63 levels.
  auto at_cap = core::chunk_tree(test::nested_containers(core::kTagSceneContainer, core::kMaxChunkDepth - 1), "cap");
  ASSERT_TRUE(at_cap.ok()) << at_cap.error().to_string();
  EXPECT_EQ(at_cap->size(), size_t(core::kMaxChunkDepth));
  EXPECT_EQ(at_cap->back().depth, core::kMaxChunkDepth - 1);
  EXPECT_FALSE(core::chunk_tree(test::nested_containers(core::kTagSceneContainer, core::kMaxChunkDepth), "over").ok());
}

// LOD headers 42 bytes apart whose blocks each run to the
// end of the payload alias the same bytes; each block reserved voxels for all
// of them (a 253 KB file took 2.26 GB). Overlap is an error, found before the
// second block reserves anything; disjoint blocks packed as densely as the
// format allows stay within the bound.
namespace {
std::vector<uint8_t> lod_chain(int blocks, uint32_t spacing, bool to_end, size_t tail) {
  const size_t payload = size_t(blocks) * spacing + tail;
  std::vector<uint8_t> p(payload, 0);  // zero entries: direction 0, a valid step
  for (int k = 0; k < blocks; ++k) {
    const size_t h = size_t(k) * spacing;
    const bool last = k + 1 == blocks;
    const uint32_t last_byte = to_end ? uint32_t(payload - h - 1) : spacing - 1 + (last ? uint32_t(tail) : 0);
    set_u32(p, h + 0x00, last ? 0 : core::kFlagNextLod);
    set_u32(p, h + 0x04, uint32_t(payload - h));
    set_u32(p, h + 0x08, 0x3f800000);  // 1.0 units per voxel
    set_u32(p, h + 0x0C, last ? uint32_t(payload - h) : spacing);
    set_u32(p, h + 0x10, last_byte);
    set_u32(p, h + 0x26, 0);  // no entries: only the reservation for the block's bytes is at stake
  }
  auto obj = test::chunk(core::kTagObjectContainer,
                         test::chunk(core::kTagGeometryContainer, test::chunk(core::kTagVoxelObject, p)));
  return test::chunk(core::kTagFile, test::chunk(core::kTagSceneContainer, obj));
}
}  // namespace

TEST(Robust, OverlappingLodBlocksAreAnErrorWithinTheMemoryBound) {
  for (int blocks : {2, 100, 6000}) {
    const auto file = lod_chain(blocks, core::kVoxelHeaderSize, true, 4096);
    const auto d = decode_counting(file);
    EXPECT_FALSE(d.ok) << blocks;
    EXPECT_LE(d.allocated, bound(file.size())) << blocks << " blocks";
    auto m = core::read_cvr(file);
    ASSERT_FALSE(m.ok());
    EXPECT_EQ(m.error().kind, core::ErrorKind::format);
    EXPECT_NE(m.error().message.find("overlap"), std::string::npos) << m.error().to_string();
  }
  // A next header one byte before the block's end: still an overlap.
  auto file = lod_chain(2, 100, false, 64);
  set_u32(file, 8 + 8 + 8 + 8 + 8 + 0x10, 100);  // FILE/SCENE/OBJECT/GEOMETRY/VOXEL headers, then block 0's +0x10
  EXPECT_FALSE(core::read_cvr(file).ok());
}

TEST(Robust, DenselyPackedDisjointLodBlocksStayWithinTheMemoryBound) {
  // 6000 minimal blocks (header + 5 padding bytes), each ending where the next begins.
  const auto file = lod_chain(6000, core::kVoxelHeaderSize + core::kBlockPadding, false, 3000);
  const auto d = decode_counting(file);
  auto m = core::read_cvr(file);
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  EXPECT_EQ(m->objects[0].lods.size(), 6000u);
  EXPECT_LE(d.allocated, bound(file.size()));
  std::printf("6000 disjoint LOD blocks: %.2f bytes allocated per input byte\n",
              double(d.allocated) / double(file.size()));
}
