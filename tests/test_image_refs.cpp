// The PNG reader and writer on the game's reference images (real data, read
// in place; skipped when ../shared/testdata/engine-refs is absent).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/sha256.h"
#include "io/png_io.h"
#include "tests/png_check.h"
#include "testutil.h"

namespace fs = std::filesystem;
using namespace cvrsplat;

namespace {

std::string index_hash(const render::ImageU8& img) {
  std::vector<uint8_t> raw;  // row-major, width × height: the manifest's definition
  for (int y = 0; y < img.height(); ++y) raw.insert(raw.end(), img.row(y), img.row(y) + img.width());
  return io::sha256_hex(raw);
}

}  // namespace

// Every reference of REFS/manifest.json decodes to the raw indices the
// manifest hashes, and writing them back (with and without a coverage mask)
// loses nothing.
static void check_refs(const std::string& refs) {
  std::ifstream mf(refs + "/manifest.json");
  ASSERT_TRUE(mf) << "manifest.json missing in " << refs;
  const auto manifest = nlohmann::json::parse(mf);
  const fs::path tmp = fs::temp_directory_path() / ("cvrsplat_refs_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string out = (tmp / "again.png").string();
  int checked = 0, listed = 0;
  for (const auto& [name, entry] : manifest.items()) {
    if (!test::in_sample(size_t(listed++))) continue;
    auto img = io::read_indexed_png(refs + "/" + name);
    ASSERT_TRUE(img.ok()) << img.error().to_string();
    ASSERT_EQ(img->indices.width(), entry["size"][0].get<int>()) << name;
    ASSERT_EQ(img->indices.height(), entry["size"][1].get<int>()) << name;
    ASSERT_EQ(index_hash(img->indices), entry["sha256_indices"].get<std::string>()) << name;
    render::ImageU8 coverage(img->indices.width(), img->indices.height());
    int drawn = 0;
    for (int y = 0; y < coverage.height(); ++y)
      for (int x = 0; x < coverage.width(); ++x) {
        coverage.at(x, y) = img->indices.at(x, y) != 0;  // single-file refs: no voxel writes 0
        drawn += coverage.at(x, y);
      }
    ASSERT_EQ(drawn, entry["pixels"].get<int>()) << name;

    for (const render::ImageU8* cov : std::array<const render::ImageU8*, 2>{nullptr, &coverage}) {
      ASSERT_TRUE(io::write_indexed_png(out, img->indices, cov, img->palette, 6).ok());
      auto back = test::read_png_indexed(out);
      ASSERT_TRUE(back.ok()) << back.error().to_string();
      ASSERT_TRUE(back->indices == img->indices) << name;
      ASSERT_EQ(back->palette, img->palette) << name;
      ASSERT_EQ(back->alpha[0], 0) << name;
    }
    ++checked;
  }
  fs::remove_all(tmp);
  EXPECT_EQ(listed, 1472);
  EXPECT_EQ(checked, (listed + test::sample_stride() - 1) / test::sample_stride());
}

TEST(ImageRefs, ReadsAndRewritesEveryReferenceExactly) {
  const std::string refs = test::refs_dir();
  if (refs.empty()) GTEST_SKIP() << "no engine-refs folder (../shared/testdata/engine-refs)";
  check_refs(refs);
}

TEST(ImageRefs, ReadsAndRewritesEveryShippedLightReferenceExactly) {
  const std::string refs = test::refs_dir() + "/shipped-light";
  if (test::refs_dir().empty() || !fs::exists(refs + "/manifest.json")) GTEST_SKIP() << "no " << refs;
  check_refs(refs);
}
