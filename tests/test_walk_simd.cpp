// The Highway walk kernel (core/walk.h) against the scalar reference, bit for
// bit, on every compiled and supported target: every chain of every real
// file, and random entry runs with STOPs and invalid codes at random places,
// every length 0..80 and both a tight and a generous readable size.
#include <gtest/gtest.h>

#include <hwy/targets.h>
#include <random>
#include <string>
#include <vector>

#include "core/cvr_read.h"
#include "core/walk.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

#if CVRSPLAT_FORCE_SCALAR
TEST(WalkSimd, ForcedScalar) { GTEST_SKIP() << "built with CVRSPLAT_FORCE_SCALAR: no SIMD kernel"; }
#else

struct Walked {
  std::vector<int16_t> x, y, z;
  std::vector<uint16_t> normal;
  std::vector<uint8_t> colour, dir;
  core::WalkPos pos{};
  size_t count = 0;
  bool operator==(const Walked&) const = default;

  // Sized to `count` entries plus one whole vector of slack, pre-filled so
  // that a kernel writing past what it returns is caught too.
  explicit Walked(size_t n) : x(n + 64, 7), y(n + 64, 7), z(n + 64, 7), normal(n + 64, 7),
                              colour(n + 64, 7), dir(n + 64, 7) {}
  core::WalkOut out() { return {x.data(), y.data(), z.data(), normal.data(), colour.data(), dir.data()}; }
};

// Runs the reference and the dispatched kernel on every target; returns how many differed.
int compare(const uint8_t* src, size_t count, size_t readable, core::WalkPos start, const std::string& what) {
  Walked ref(count);
  ref.pos = start;
  ref.count = core::walk_run_scalar(src, count, readable, ref.pos, ref.out());
  int bad = 0;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    Walked fast(count);
    fast.pos = start;
    fast.count = core::walk_run_simd(src, count, readable, fast.pos, fast.out());
    if (!(fast == ref) && ++bad <= 3)
      ADD_FAILURE() << what << " differs on target " << hwy::TargetName(target) << " (walked "
                    << fast.count << " vs " << ref.count << ")";
  }
  hwy::SetSupportedTargetsForTest(0);
  return bad;
}

TEST(WalkSimd, BitIdenticalOnEveryRealChain) {
  const auto files = test::smac_cvr_files();
  if (files.empty()) GTEST_SKIP() << "real data absent (../shared/testdata/smac)";
  size_t chains = 0, entries = 0;
  for (const auto& f : files) {
    auto bytes = core::read_file_bytes(f);
    ASSERT_TRUE(bytes) << bytes.error().to_string();
    auto m = core::read_cvr(*bytes, f);
    ASSERT_TRUE(m) << m.error().to_string();
    for (const auto& o : m->objects)
      for (const auto& b : o.lods)
        for (const auto& c : b.chains) {
          // §1.3: entries follow the 32-byte jump header, or the 42-byte VOXEL_HEADER.
          const uint64_t q = b.jump_groups() ? c.header_offset + 32 : b.file_offset + 42;
          EXPECT_EQ(compare(bytes->data() + q, c.entries, bytes->size() - q, {c.start[0], c.start[1], c.start[2]},
                            f + " chain at " + std::to_string(q)), 0);
          ++chains;
          entries += c.entries;
        }
  }
  std::printf("walk: %zu chains, %zu entries x %zu targets compared\n", chains, entries,
              hwy::SupportedAndGeneratedTargets().size());
  EXPECT_EQ(entries, 1834327u);  // every entry of the 100 files, STOPs included
}

TEST(WalkSimd, BitIdenticalOnRandomRuns) {
  std::mt19937 rng(12345);
  for (size_t count = 0; count <= 80; ++count)
    for (int variant = 0; variant < 6; ++variant) {
      std::vector<uint8_t> bytes(3 * count + 64);
      for (auto& b : bytes) b = uint8_t(rng());
      for (size_t i = 0; i < count; ++i) bytes[3 * i] = uint8_t((rng() % 26) << 3 | (rng() & 7));
      if (variant >= 2 && count > 0) {  // a STOP (26) or an invalid code (27..31) somewhere
        const size_t at = rng() % count;
        bytes[3 * at] = uint8_t((26 + (variant - 2) % 6) << 3 | (bytes[3 * at] & 7));
      }
      const size_t readable = variant % 2 ? 3 * count : bytes.size();
      const core::WalkPos start{int32_t(rng() % 2000) - 1000, -32767 + 100, 32767 - 100};
      EXPECT_EQ(compare(bytes.data(), count, readable, start,
                        "count " + std::to_string(count) + " variant " + std::to_string(variant)),
                0);
    }
}
#endif

}  // namespace
}  // namespace cvrsplat
