// core/result.h: make_error, the kinds and their names, errno_kind, and the
// CVRSPLAT_TRY / CVRSPLAT_RETURN_IF_ERROR macros; then one error of each kind
// the core library gives, each from a real input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/chunks.h"
#include "core/cvr_read.h"
#include "core/file_read.h"
#include "core/result.h"
#include "tests/testutil.h"

using namespace cvrsplat;
namespace fs = std::filesystem;

namespace {

core::Result<int> half(int v) {
  if (v % 2) return core::make_error(core::ErrorKind::usage, "odd: " + std::to_string(v));
  return v / 2;
}

// Two halvings through CVRSPLAT_TRY: the first error is passed on unchanged.
core::Result<int> quarter(int v) {
  CVRSPLAT_TRY(h, half(v));
  CVRSPLAT_TRY(q, half(h));
  return q;
}

core::Status even(int v) {
  CVRSPLAT_RETURN_IF_ERROR(half(v));
  return core::Ok{};
}

fs::path scratch(const std::string& name) {
  return fs::path(test::binary_dir()) / ("result_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace

TEST(Result, MakeErrorFillsEveryField) {
  const core::Error e = core::make_error(core::ErrorKind::limit, "a.cvr", "FILE/SCENE_CONTAINER", 0x10, "too deep");
  EXPECT_EQ(e.kind, core::ErrorKind::limit);
  EXPECT_EQ(e.file, "a.cvr");
  EXPECT_EQ(e.chunk_path, "FILE/SCENE_CONTAINER");
  EXPECT_EQ(e.offset, 0x10u);
  EXPECT_EQ(e.to_string(), "a.cvr: FILE/SCENE_CONTAINER @0x10: too deep");
  const core::Error named = core::make_error(core::ErrorKind::io, "out.png", "write: No space left on device");
  EXPECT_EQ(named.to_string(), "out.png: write: No space left on device");
  const core::Error bare = core::make_error(core::ErrorKind::usage, "facing 9 is outside 0..7");
  EXPECT_TRUE(bare.file.empty() && bare.chunk_path.empty() && bare.offset == 0);
  EXPECT_EQ(bare.to_string(), "facing 9 is outside 0..7");
}

TEST(Result, KindNamesAndErrno) {
  EXPECT_STREQ(core::kind_name(core::ErrorKind::format), "format");
  EXPECT_STREQ(core::kind_name(core::ErrorKind::io), "io");
  EXPECT_STREQ(core::kind_name(core::ErrorKind::limit), "limit");
  EXPECT_STREQ(core::kind_name(core::ErrorKind::not_found), "not_found");
  EXPECT_STREQ(core::kind_name(core::ErrorKind::usage), "usage");
  EXPECT_EQ(core::errno_kind(ENOENT), core::ErrorKind::not_found);
  EXPECT_EQ(core::errno_kind(ENOTDIR), core::ErrorKind::not_found);
  EXPECT_EQ(core::errno_kind(EACCES), core::ErrorKind::io);
  EXPECT_EQ(core::errno_kind(EIO), core::ErrorKind::io);
  EXPECT_EQ(core::Error{}.kind, core::ErrorKind::format);  // the default
}

TEST(Result, TryPassesTheFirstErrorOn) {
  ASSERT_TRUE(quarter(8).ok());
  EXPECT_EQ(*quarter(8), 2);
  auto first = quarter(3);
  ASSERT_FALSE(first.ok());
  EXPECT_EQ(first.error().kind, core::ErrorKind::usage);
  EXPECT_EQ(first.error().message, "odd: 3");
  auto second = quarter(6);  // 6 halves to 3, which fails
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().message, "odd: 3");
  EXPECT_TRUE(even(4).ok());
  ASSERT_FALSE(even(5).ok());
  EXPECT_EQ(even(5).error().kind, core::ErrorKind::usage);
}

// One input per kind the core library can give.
TEST(Result, CoreGivesEachKindFromItsInput) {
  const fs::path file = scratch("small.bin");
  std::ofstream(file, std::ios::binary) << "not a cvr, twenty bytes";
  auto format = core::load_cvr(file.string());
  ASSERT_FALSE(format.ok());
  EXPECT_EQ(format.error().kind, core::ErrorKind::format) << format.error().to_string();

  auto limit = core::read_file_bytes(file.string(), 4);
  ASSERT_FALSE(limit.ok());
  EXPECT_EQ(limit.error().kind, core::ErrorKind::limit) << limit.error().to_string();

  auto missing = core::load_cvr(scratch("absent.cvr").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, core::ErrorKind::not_found) << missing.error().to_string();
  auto under_a_file = core::read_file_bytes((file / "x").string());  // ENOTDIR
  ASSERT_FALSE(under_a_file.ok());
  EXPECT_EQ(under_a_file.error().kind, core::ErrorKind::not_found) << under_a_file.error().to_string();

  const fs::path dir = scratch("dir.cvr");
  fs::create_directories(dir);
  auto io = core::load_cvr(dir.string());
  ASSERT_FALSE(io.ok());
  EXPECT_EQ(io.error().kind, core::ErrorKind::io) << io.error().to_string();

  const auto deep = test::nested_containers(core::kTagSceneContainer, core::kMaxChunkDepth + 1);
  auto tree = core::chunk_tree(deep, "deep");
  ASSERT_FALSE(tree.ok());
  EXPECT_EQ(tree.error().kind, core::ErrorKind::limit);
  fs::remove(file);
  fs::remove(dir);
}
