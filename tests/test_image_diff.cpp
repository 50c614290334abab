// Image comparison (io/image_diff.h) and the `cvrsplat diff` command.
#include <gtest/gtest.h>

#include "tests/testutil.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "io/image_diff.h"
#include "io/png_io.h"
#include "tests/png_check.h"

namespace fs = std::filesystem;
using namespace cvrsplat;
using namespace cvrsplat::render;

namespace {

ImageRgba8 checker(int w, int h) {
  ImageRgba8 img;
  img.resize(w, h, w + 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = {uint8_t(10 * x), uint8_t(20 * y), uint8_t((x + y) & 1 ? 200 : 30), 255};
  return img;
}

}  // namespace

TEST(ImageDiff, IdenticalImages) {
  const ImageRgba8 a = checker(8, 5);
  ImageRgba8 b(8, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 8; ++x) b.at(x, y) = a.at(x, y);
  const io::DiffStats s = io::compare_images(a, b);
  EXPECT_EQ(s.pixels, 40u);
  EXPECT_EQ(s.differing, 0u);
  EXPECT_EQ(s.failing, 0u);
  EXPECT_EQ(s.max_error, 0);
  EXPECT_EQ(s.max_channel, -1);
  EXPECT_EQ(s.first.x, -1);
  EXPECT_TRUE(std::isinf(s.psnr));
  EXPECT_TRUE(io::passes(s));
}

TEST(ImageDiff, CountsFirstPixelMaxAndPsnr) {
  const ImageRgba8 a = checker(10, 10);
  ImageRgba8 b = checker(10, 10);
  b.at(7, 2).g += 3;   // first in row-major order, within threshold 3
  b.at(1, 6).b -= 40;  // the largest
  b.at(9, 9).r += 40;  // ties the largest later: max_at stays the first
  const io::DiffStats s = io::compare_images(a, b, 3);
  EXPECT_EQ(s.differing, 3u);
  EXPECT_EQ(s.failing, 2u);
  EXPECT_EQ(s.first.x, 7);
  EXPECT_EQ(s.first.y, 2);
  EXPECT_EQ(s.first.a, a.at(7, 2));
  EXPECT_EQ(s.first.b, b.at(7, 2));
  EXPECT_EQ(s.max_error, 40);
  EXPECT_EQ(s.max_channel, 2);
  EXPECT_EQ(s.max_at.x, 1);
  EXPECT_EQ(s.max_at.y, 6);
  EXPECT_EQ(s.max_at.b, b.at(1, 6));
  // 400 channel values; squared error 9 + 1600 + 1600.
  EXPECT_NEAR(s.mean_error, 83.0 / 400.0, 1e-12);
  const double mse = 3209.0 / 400.0;
  EXPECT_NEAR(s.rms_error, std::sqrt(mse), 1e-12);
  EXPECT_NEAR(s.psnr, 10.0 * std::log10(255.0 * 255.0 / mse), 1e-9);
  EXPECT_DOUBLE_EQ(s.percent(s.failing), 2.0);

  EXPECT_FALSE(io::passes(s));
  EXPECT_TRUE(io::passes(s, 2));
  EXPECT_FALSE(io::passes(s, 1));
  EXPECT_TRUE(io::passes(s, 0, 2.0));
  EXPECT_FALSE(io::passes(s, 0, 1.9));
  EXPECT_TRUE(io::passes(io::compare_images(a, b, 40)));  // threshold is "more than"
}

TEST(ImageDiff, BothTransparentIsEqualWhateverTheColour) {
  ImageRgba8 a(2, 1, {0, 0, 0, 0}), b(2, 1, {9, 8, 7, 0});
  EXPECT_EQ(io::compare_images(a, b).differing, 0u);
  b.at(1, 0).a = 1;  // now visible in B
  const io::DiffStats s = io::compare_images(a, b);
  EXPECT_EQ(s.differing, 1u);
  EXPECT_EQ(s.max_error, 9);
}

TEST(ImageDiff, SizeMismatchFails) {
  const io::DiffStats s = io::compare_images(checker(4, 4), checker(4, 5));
  EXPECT_FALSE(s.same_size());
  EXPECT_EQ(s.height_b, 5);
  EXPECT_EQ(s.pixels, 0u);
  EXPECT_FALSE(io::passes(s, 1000, 100.0));
  EXPECT_TRUE(io::make_diff_image(checker(4, 4), checker(4, 5)).empty());
}

TEST(ImageDiff, DiffImageMarksFailingAndWithinThreshold) {
  const ImageRgba8 a = checker(3, 1);
  ImageRgba8 b = checker(3, 1);
  b.at(0, 0).r += 1;
  b.at(2, 0).r += 9;
  const ImageRgba8 d = io::make_diff_image(a, b, 4);
  EXPECT_EQ(d.at(0, 0), (Rgba8{255, 160, 0, 255}));
  EXPECT_EQ(d.at(2, 0), (Rgba8{255, 0, 0, 255}));
  const Rgba8 ctx = d.at(1, 0);
  EXPECT_EQ(ctx.r, ctx.g);
  EXPECT_LE(ctx.r, 64);
  EXPECT_EQ(ctx.a, 255);
}

// ---------------------------------------------------------------- CLI

namespace {

// The built CLI, output and exit code (testutil's run_command).
cvrsplat::test::CommandRun run_cli(const std::string& args) {
  return cvrsplat::test::run_command(std::string(CVRSPLAT_EXE) + " " + args);
}

class DiffCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cvrsplat_diff_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    ImageRgba8 a = checker(20, 10), b = checker(20, 10);
    b.at(4, 3).g += 5;
    ASSERT_TRUE(io::write_rgba_png(f("a.png"), a, 6).ok());
    ASSERT_TRUE(io::write_rgba_png(f("a2.png"), a, 1).ok());
    ASSERT_TRUE(io::write_rgba_png(f("b.png"), b, 6).ok());
    ASSERT_TRUE(io::write_rgba_png(f("small.png"), checker(20, 9), 6).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string f(const std::string& n) const { return (dir_ / n).string(); }
  fs::path dir_;
};

}  // namespace

TEST_F(DiffCli, ExitCodesAndReport) {
  auto same = run_cli("diff " + f("a.png") + " " + f("a2.png") + " -o " + f("d0.png"));
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_NE(same.out.find("PASS"), std::string::npos);
  EXPECT_FALSE(fs::exists(f("d0.png")));  // nothing differs: no image

  auto diff = run_cli("diff " + f("a.png") + " " + f("b.png") + " -o " + f("d.png"));
  EXPECT_EQ(diff.code, 1) << diff.out;
  EXPECT_NE(diff.out.find("Max error  = 5 @ (4, 3, G)"), std::string::npos) << diff.out;
  EXPECT_NE(diff.out.find("1 pixels (0.5%) over 0"), std::string::npos) << diff.out;
  EXPECT_NE(diff.out.find("FAILURE"), std::string::npos);
  auto img = cvrsplat::test::read_png_rgba(f("d.png"));
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->at(4, 3), (Rgba8{255, 0, 0, 255}));

  EXPECT_EQ(run_cli("diff --fail 5 " + f("a.png") + " " + f("b.png")).code, 0);
  EXPECT_EQ(run_cli("diff --fail-count 1 " + f("a.png") + " " + f("b.png")).code, 0);
  EXPECT_EQ(run_cli("diff --fail-percent 0.5 " + f("a.png") + " " + f("b.png")).code, 0);
  EXPECT_EQ(run_cli("diff --fail-percent 0.4 " + f("a.png") + " " + f("b.png")).code, 1);

  auto size = run_cli("diff " + f("a.png") + " " + f("small.png"));
  EXPECT_EQ(size.code, 1);
  EXPECT_NE(size.out.find("20x10 vs 20x9"), std::string::npos) << size.out;

  auto missing = run_cli("diff " + f("a.png") + " " + f("nope.png"));
  EXPECT_EQ(missing.code, 1);  // the file is the problem, not the usage
  EXPECT_NE(missing.out.find(f("nope.png")), std::string::npos) << missing.out;

  auto self = run_cli("diff " + f("a.png") + " " + f("b.png") + " -o " + f("b.png"));
  EXPECT_EQ(self.code, 2) << self.out;
  EXPECT_TRUE(cvrsplat::test::read_png_rgba(f("b.png")).ok());  // input untouched
}

// The CLI links no OpenImageIO. ld.so's own record (LD_DEBUG=files)
// of every object it maps for `cvrsplat --version` and `diff` of two PNGs.
TEST_F(DiffCli, CliLoadsNoOpenImageIo) {
  for (const std::string& args : {std::string("--version"), "diff " + f("a.png") + " " + f("b.png")}) {
    auto run = cvrsplat::test::run_command("LD_DEBUG=files " + std::string(CVRSPLAT_EXE) + " " + args);
    EXPECT_NE(run.out.find("generating link map"), std::string::npos) << run.out;  // the probe works
    EXPECT_EQ(run.out.find("libOpenImageIO"), std::string::npos) << args;
  }
}

// A non-PNG input (binary PPM, which OpenImageIO reads) is compared by
// cvrsplat-diff, run by `cvrsplat diff` with the same options; the report
// and verdict are the same as for PNGs.
TEST_F(DiffCli, OtherFormatsGoThroughCvrsplatDiff) {
  const ImageRgba8 a = checker(20, 10);
  std::string ppm = "P6\n20 10\n255\n";
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) {
      const Rgba8 p = a.at(x, y);
      ppm += char(p.r);
      ppm += char(y == 3 && x == 4 ? p.g + 5 : p.g);
      ppm += char(p.b);
    }
  FILE* out = std::fopen(f("b.ppm").c_str(), "wb");
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(std::fwrite(ppm.data(), 1, ppm.size(), out), ppm.size());
  ASSERT_EQ(std::fclose(out), 0);

  auto diff = run_cli("diff " + f("a.png") + " " + f("b.ppm") + " -o " + f("d.png"));
  EXPECT_EQ(diff.code, 1) << diff.out;
  EXPECT_NE(diff.out.find("Max error  = 5 @ (4, 3, G)"), std::string::npos) << diff.out;
  auto img = cvrsplat::test::read_png_rgba(f("d.png"));
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->at(4, 3), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(run_cli("diff --fail 5 " + f("b.ppm") + " " + f("a.png")).code, 0);
  EXPECT_EQ(run_cli("diff --fail-percent 0.5 " + f("a.png") + " " + f("b.ppm")).code, 0);
  auto garbage = run_cli("diff " + f("a.png") + " " + f("a.png").substr(0, f("a.png").size() - 4));
  EXPECT_EQ(garbage.code, 1) << garbage.out;  // missing: an input problem, named by the PNG reader
}
