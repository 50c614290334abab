// Robustness of the decoder on real data (issue 8): prefix sweeps,
// random corruptions, a large non-.cvr file, and the memory bound, asserted
// by counting every allocation rather than by timing.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <random>

#include "core/chunks.h"
#include "core/cvr_read.h"
#include "tests/alloc_counter.h"
#include "tests/testutil.h"

using namespace cvrsplat;
using test::g_allocated;
namespace fs = std::filesystem;

namespace {

struct Decoded {
  bool ok;
  uint64_t allocated;
};

Decoded decode_counting(const std::vector<uint8_t>& bytes) {
  const uint64_t before = g_allocated.load();
  auto m = core::read_cvr(bytes, "sweep");
  const uint64_t used = g_allocated.load() - before;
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
    size_t errors = 0, patched_ok = 0;
    for (size_t n = 0; n < full.size(); ++n) {
      std::vector<uint8_t> prefix(full.begin(), full.begin() + long(n));
      errors += !core::read_cvr(prefix).ok();  // as cut: the FILE size disagrees
      if (n < 8) continue;
      set_u32(prefix, 4, uint32_t(n));
      const auto d = decode_counting(prefix);
      patched_ok += d.ok;  // a cut exactly between FILE's children is a valid file
      ASSERT_LE(d.allocated, bound(n)) << name << " prefix " << n;
    }
    EXPECT_EQ(errors, full.size()) << name << ": a strict prefix never decodes";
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
  const uint64_t before = g_allocated.load();
  core::ReadStats stats;
  auto m = core::load_cvr(p.string(), &stats);
  const uint64_t used = g_allocated.load() - before;
  fs::remove(p);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(stats.bytes_read, 8u);
  EXPECT_LT(used, 64u * 1024);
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
  EXPECT_NE(m.error().message.find("claims"), std::string::npos);
}
