// Image buffers, PNG round trips, atomic output files, SHA-256.
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/sha256.h"
#include "io/image_read_oiio.h"
#include "io/atomic_file.h"
#include "render/image.h"
#include "io/png_codec.h"  // encode_png: the IDAT split below
#include "io/png_io.h"
#include "tests/png_check.h"

namespace fs = std::filesystem;
using namespace cvrsplat;
using render::ImageRgba8;
using render::ImageU8;
using io::Palette;
using render::Rgba8;

namespace {

// A fresh folder per test under the build tree's temp area.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("cvrsplat_test_image_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename().string());
    return out;
  }

 private:
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

Palette test_palette() {
  Palette p{};
  for (int i = 0; i < 256; ++i)
    p[i] = {uint8_t(i), uint8_t(255 - i), uint8_t((i * 7) & 255)};
  p[0] = {0, 0, 0};
  return p;
}

ImageU8 ramp_indices(int w, int h) {
  ImageU8 img;
  img.resize(w, h, w + 5);  // padded stride: the writer must use row(), not width
  img.fill(0xEE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = uint8_t((x + 3 * y) % 256);
  return img;
}

}  // namespace

// ---------------------------------------------------------------- Image<T>

TEST(Image, StrideRowAndAt) {
  render::ImageU16 img;
  img.resize(3, 2, 8);
  EXPECT_EQ(img.width(), 3);
  EXPECT_EQ(img.height(), 2);
  EXPECT_EQ(img.stride(), 8);
  img.fill(7);
  img.at(2, 1) = 42;
  EXPECT_EQ(img.row(1)[2], 42);
  EXPECT_EQ(img.data()[8 + 2], 42);
  EXPECT_EQ(img.at(0, 0), 7);
}

TEST(Image, ResizeReusesCapacity) {
  ImageU8 img(64, 64);
  const uint8_t* before = img.data();
  const size_t cap = img.capacity();
  img.resize(16, 8);
  EXPECT_EQ(img.stride(), 16);
  EXPECT_EQ(img.data(), before);
  EXPECT_EQ(img.capacity(), cap);
  img.resize(32, 128);  // same element count: still no allocation
  EXPECT_EQ(img.data(), before);
  img.resize(65, 64);
  EXPECT_GE(img.capacity(), size_t(65 * 64));
}

// Buffers are calloc'd and copied as bytes (render/image.h): a new image is
// zero, copies are deep and independent, a move leaves the source empty, and
// growing after a copy from a smaller image gives zeros, as a vector did.
TEST(Image, NewIsZeroCopiesAreDeepGrowthIsZero) {
  render::ImageRgba8 a(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(a.at(x, y), render::Rgba8{});
  a.at(4, 2) = {1, 2, 3, 4};
  render::ImageRgba8 b = a;
  EXPECT_EQ(a, b);
  EXPECT_NE(a.data(), b.data());
  b.at(0, 0) = {9, 9, 9, 9};
  EXPECT_EQ(a.at(0, 0), render::Rgba8{});
  render::ImageRgba8 c(2, 2, {7, 7, 7, 7});
  b = c;  // into the larger buffer: 4 of its 15 elements now owned
  EXPECT_EQ(b, c);
  EXPECT_EQ(b.capacity(), 4u);
  b.resize(5, 3);
  for (int i = 4; i < 15; ++i) EXPECT_EQ(b.data()[i], render::Rgba8{}) << i;
  render::ImageRgba8 d = std::move(b);
  EXPECT_EQ(d.width(), 5);
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.capacity(), 0u);
  d.resize(40, 40);  // grown: the old elements kept, the new zero
  EXPECT_EQ(d.data()[0], (render::Rgba8{7, 7, 7, 7}));
  EXPECT_EQ(d.data()[40 * 40 - 1], render::Rgba8{});
}

TEST(Image, StrideBelowWidthAndNegativeSizes) {
  ImageU8 img;
  img.resize(10, 2, 4);
  EXPECT_EQ(img.stride(), 10);
  img.resize(-3, 5);
  EXPECT_TRUE(img.empty());
  EXPECT_EQ(img.width(), 0);
}

TEST(Image, EqualityIgnoresPadding) {
  ImageU8 a = ramp_indices(7, 3);
  ImageU8 b(7, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x) b.at(x, y) = a.at(x, y);
  EXPECT_TRUE(a == b);
  b.at(6, 2) ^= 1;
  EXPECT_FALSE(a == b);
}

// ---------------------------------------------------------------- PNG

TEST(Png, RgbaRoundTripKeepsStraightAlpha) {
  TempDir dir;
  ImageRgba8 img;
  img.resize(5, 4, 9);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x)
      img.at(x, y) = {uint8_t(40 * x), uint8_t(60 * y), uint8_t(x * y * 10), uint8_t(x * 63)};
  img.at(1, 1) = {200, 100, 50, 0};    // colour under zero alpha must survive
  img.at(2, 3) = {201, 99, 13, 128};   // partial alpha: no premultiply round trip
  const std::string path = dir.file("rgba.png");
  ASSERT_TRUE(io::write_rgba_png(path, img, 9).ok());
  auto back = test::read_png_rgba(path);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_TRUE(*back == img);
}

TEST(Png, CompressionLevelChangesSizeNotPixels) {
  TempDir dir;
  ImageRgba8 img(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) img.at(x, y) = {uint8_t(x), uint8_t(x ^ y), 0, 255};
  ASSERT_TRUE(io::write_rgba_png(dir.file("l0.png"), img, 0).ok());
  ASSERT_TRUE(io::write_rgba_png(dir.file("l9.png"), img, 9).ok());
  EXPECT_LT(fs::file_size(dir.file("l9.png")), fs::file_size(dir.file("l0.png")));
  EXPECT_TRUE(*test::read_png_rgba(dir.file("l0.png")) == img);
}

TEST(Png, IndexedRoundTripKeepsIndicesPaletteAndTransparency) {
  TempDir dir;
  const Palette pal = test_palette();
  const ImageU8 idx = ramp_indices(37, 11);
  const std::string path = dir.file("idx.png");
  ASSERT_TRUE(io::write_indexed_png(path, idx, nullptr, pal, 6).ok());
  auto back = test::read_png_indexed(path);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_TRUE(back->indices == idx);
  EXPECT_EQ(back->palette, pal);
  EXPECT_EQ(back->alpha[0], 0);
  for (int i = 1; i < 256; ++i) ASSERT_EQ(back->alpha[i], 255) << i;

  // The same file through OIIO: index 0 is see-through, the rest opaque palette colours.
  auto rgba = test::read_png_rgba(path);
  ASSERT_TRUE(rgba.ok()) << rgba.error().to_string();
  EXPECT_EQ(rgba->at(0, 0).a, 0);
  const uint8_t i5 = idx.at(5, 2);
  EXPECT_EQ(rgba->at(5, 2), (Rgba8{pal[i5][0], pal[i5][1], pal[i5][2], 255}));
}

TEST(Png, CoverageMakesUndrawnTransparent) {
  TempDir dir;
  const Palette pal = test_palette();
  ImageU8 idx(4, 2, 77), cov(4, 2, 0);
  cov.at(1, 0) = 1;
  idx.at(1, 0) = 12;
  const std::string path = dir.file("cov.png");
  ASSERT_TRUE(io::write_indexed_png(path, idx, &cov, pal, 6).ok());
  auto back = test::read_png_indexed(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->indices.at(1, 0), 12);
  EXPECT_EQ(back->indices.at(0, 0), 0);  // undrawn 77 becomes the background 0
  EXPECT_EQ(back->alpha[0], 0);
}

// A drawn pixel with index 0 (faction tables) must stay visible and keep its index.
TEST(Png, DrawnIndexZeroStaysVisible) {
  TempDir dir;
  const Palette pal = test_palette();
  ImageU8 idx(6, 1, 0), cov(6, 1, 1);
  for (int x = 0; x < 6; ++x) idx.at(x, 0) = uint8_t(x);  // 0..5 all drawn
  cov.at(5, 0) = 0;                                       // except the last
  EXPECT_EQ(io::pick_transparent_index(idx, cov), 5);
  const std::string path = dir.file("zero.png");
  ASSERT_TRUE(io::write_indexed_png(path, idx, &cov, pal, 6).ok());
  auto back = test::read_png_indexed(path);
  ASSERT_TRUE(back.ok());
  for (int x = 0; x < 5; ++x) EXPECT_EQ(back->indices.at(x, 0), x);
  EXPECT_EQ(back->indices.at(5, 0), 5);
  EXPECT_EQ(back->alpha[0], 255);  // the drawn black stays opaque
  EXPECT_EQ(back->alpha[5], 0);    // the spare index is the background
  EXPECT_EQ(back->palette, pal);   // palette unchanged
  auto rgba = test::read_png_rgba(path);
  ASSERT_TRUE(rgba.ok());
  EXPECT_EQ(rgba->at(0, 0), (Rgba8{0, 0, 0, 255}));
  EXPECT_EQ(rgba->at(5, 0).a, 0);
}

// Every index drawn: no spare, so drawn 0 moves to the nearest other colour.
TEST(Png, DrawnIndexZeroWithoutSpareIndexRemaps) {
  TempDir dir;
  Palette pal = test_palette();
  pal[200] = {0, 0, 0};  // exact duplicate of entry 0
  ImageU8 idx(256, 2, 0), cov(256, 2, 1);
  for (int x = 0; x < 256; ++x) idx.at(x, 0) = uint8_t(x);
  cov.at(3, 1) = 0;
  EXPECT_EQ(io::pick_transparent_index(idx, cov), -1);
  const std::string path = dir.file("full.png");
  ASSERT_TRUE(io::write_indexed_png(path, idx, &cov, pal, 6).ok());
  auto back = test::read_png_indexed(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->indices.at(0, 0), 200);
  EXPECT_EQ(back->indices.at(0, 1), 200);
  EXPECT_EQ(back->indices.at(3, 1), 0);
  EXPECT_EQ(back->indices.at(17, 0), 17);
  EXPECT_EQ(back->alpha[0], 0);
}

TEST(Png, ReadIndexedRejectsRgbAndGarbage) {
  TempDir dir;
  ASSERT_TRUE(io::write_rgba_png(dir.file("rgba.png"), ImageRgba8(2, 2, {1, 2, 3, 4}), 6).ok());
  auto r = io::read_indexed_png(dir.file("rgba.png"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, core::ErrorKind::format);
  EXPECT_NE(r.error().message.find("not a palette PNG"), std::string::npos);
  EXPECT_EQ(r.error().file, dir.file("rgba.png"));

  std::ofstream(dir.file("junk.png")) << "definitely not a png";
  auto junk = io::read_indexed_png(dir.file("junk.png"));
  ASSERT_FALSE(junk.ok());
  EXPECT_EQ(junk.error().kind, core::ErrorKind::format);
  auto absent = io::read_indexed_png(dir.file("absent.png"));
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.error().kind, core::ErrorKind::not_found);
  auto absent_oiio = io::read_image_oiio(dir.file("absent.png"));
  ASSERT_FALSE(absent_oiio.ok());
  EXPECT_EQ(absent_oiio.error().kind, core::ErrorKind::not_found);
  EXPECT_FALSE(io::read_rgba_png(dir.file("junk.png")).ok());
  auto missing = io::read_rgba_png(dir.file("missing.png"));
  ASSERT_FALSE(missing.ok());
  EXPECT_FALSE(io::read_indexed_png(dir.file("missing.png")).ok());
}

TEST(Png, TruncatedIndexedFileIsAnError) {
  TempDir dir;
  const std::string path = dir.file("t.png");
  ASSERT_TRUE(io::write_indexed_png(path, ramp_indices(50, 50), nullptr, test_palette(), 0).ok());
  std::string bytes = slurp(path);
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  auto r = io::read_indexed_png(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, path);
}

// A header claiming 100000 × 1 pixels is refused before anything is allocated
// for it (libpng user limits, 32768 per side), by both readers.
TEST(Png, OversizedHeaderIsAnError) {
  TempDir dir;
  const std::string path = dir.file("huge.png");
  ASSERT_TRUE(io::write_indexed_png(path, ImageU8(1, 1), nullptr, test_palette(), 6).ok());
  std::string b = slurp(path);
  ASSERT_EQ(b.substr(12, 4), "IHDR");
  const uint32_t width = 100000;
  for (int i = 0; i < 4; ++i) b[16 + i] = char(width >> (24 - 8 * i));
  const uint32_t crc = uint32_t(::crc32(0, reinterpret_cast<const Bytef*>(b.data() + 12), 17));
  for (int i = 0; i < 4; ++i) b[29 + i] = char(crc >> (24 - 8 * i));
  std::ofstream(path, std::ios::binary) << b;
  auto r = io::read_indexed_png(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, path);
  EXPECT_NE(r.error().message.find("IHDR"), std::string::npos) << r.error().message;
  auto rgba = io::read_rgba_png(path);  // the same libpng limit
  ASSERT_FALSE(rgba.ok());
  EXPECT_NE(rgba.error().message.find("IHDR"), std::string::npos) << rgba.error().message;
  auto oiio = io::read_image_oiio(path);  // cvrsplat-diff's reader has its own limit
  ASSERT_FALSE(oiio.ok());
  EXPECT_EQ(oiio.error().kind, core::ErrorKind::limit);
  EXPECT_NE(oiio.error().message.find("100000x1"), std::string::npos) << oiio.error().message;
}

TEST(Png, LowBitDepthPaletteIsUnpacked) {
  // A 2-bit palette PNG made with libpng directly.
  TempDir dir;
  const std::string path = dir.file("bits2.png");
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, 4, 1, 2, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color plte[4] = {{0, 0, 0}, {10, 20, 30}, {40, 50, 60}, {70, 80, 90}};
  png_set_PLTE(png, info, plte, 4);
  png_write_info(png, info);
  png_byte row[1] = {0b00011011};  // indices 0 1 2 3
  png_write_row(png, row);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  auto r = io::read_indexed_png(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  for (int x = 0; x < 4; ++x) EXPECT_EQ(r->indices.at(x, 0), x);
  EXPECT_EQ(r->palette[3], (std::array<uint8_t, 3>{70, 80, 90}));
  EXPECT_EQ(r->palette[4], (std::array<uint8_t, 3>{0, 0, 0}));
  EXPECT_EQ(r->alpha[1], 255);
}

// Every PNG layout a user may hand to `diff`, written by libpng's simplified
// API, reads as the same RGBA through our reader and through OpenImageIO
// (read_png_rgba checks each pixel): grey, grey + alpha, RGB, RGBA, and a
// colour-mapped file with partial tRNS.
// ---------------------------------------------------------------- the encoder (io/png_encode.cpp)
// Every file below is read back through test::read_png_* (libpng, checked
// pixel for pixel against OpenImageIO), so the encoder is never judged by
// the project's own reader alone.
namespace {

// A sheet-like image: a transparent field (all zero, as sheets are) with
// noisy "sprites" every 40 px, one colour kept under zero alpha, and the
// coverage and indices of the same layout (index 0 drawn in one sprite).
struct SheetLike {
  ImageRgba8 rgba;
  ImageU8 index, coverage;
  SheetLike(int w, int h) : rgba(w, h), index(w, h, 0x55), coverage(w, h, 0) {
    uint32_t seed = 12345;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if ((x % 40) >= 24 || (y % 40) >= 30) continue;  // the transparent field
        seed = seed * 1664525u + 1013904223u;
        const uint8_t v = uint8_t(seed >> 24);
        rgba.at(x, y) = {uint8_t(v & 0xf0), uint8_t(x), uint8_t(y), uint8_t(v & 1 ? 255 : v)};
        index.at(x, y) = uint8_t(1 + (v & 0x3f) + (x / 40) % 3);
        coverage.at(x, y) = 1;
      }
    rgba.at(0, 0) = {9, 8, 7, 0};  // colour under zero alpha survives
  }
  // What the indexed file must hold with background index B.
  ImageU8 expected_indices(uint8_t b) const {
    ImageU8 e(index.width(), index.height());
    for (int y = 0; y < e.height(); ++y)
      for (int x = 0; x < e.width(); ++x) e.at(x, y) = coverage.at(x, y) ? index.at(x, y) : b;
    return e;
  }
};

uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// The chunk types of a PNG in order, each CRC checked with zlib's crc32 (an
// implementation independent of the encoder's).
std::vector<std::string> chunk_types(const std::vector<uint8_t>& png, size_t* largest_idat = nullptr) {
  std::vector<std::string> types;
  size_t at = 8;
  while (at + 12 <= png.size()) {
    const uint32_t n = be32(&png[at]);
    if (at + 12 + n > png.size()) break;
    const uint32_t crc = uint32_t(crc32(crc32(0, nullptr, 0), &png[at + 4], n + 4));
    EXPECT_EQ(crc, be32(&png[at + 8 + n])) << "chunk " << types.size();
    types.emplace_back(reinterpret_cast<const char*>(&png[at + 4]), 4);
    if (largest_idat && types.back() == "IDAT") *largest_idat = std::max<size_t>(*largest_idat, n);
    at += 12 + n;
  }
  EXPECT_EQ(at, png.size()) << "trailing bytes";
  return types;
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

}  // namespace

TEST(PngEncode, EveryLevelRoundTripsRgbaAndIndexed) {
  TempDir dir;
  const SheetLike s(203, 131);
  const Palette pal = test_palette();
  uintmax_t rgba_size[io::kPngMaxLevel + 1] = {};
  for (int level = 0; level <= io::kPngMaxLevel; ++level) {
    SCOPED_TRACE("level " + std::to_string(level));
    const std::string r = dir.file(std::to_string(level) + "_rgba.png");
    const std::string i = dir.file(std::to_string(level) + "_indexed.png");
    ASSERT_TRUE(io::write_rgba_png(r, s.rgba, level).ok());
    ASSERT_TRUE(io::write_indexed_png(i, s.index, &s.coverage, pal, level).ok());
    rgba_size[level] = fs::file_size(r);
    auto back = test::read_png_rgba(r);
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    EXPECT_TRUE(*back == s.rgba);
    auto idx = test::read_png_indexed(i);  // also checks PLTE + tRNS colours against OIIO
    ASSERT_TRUE(idx.ok()) << idx.error().to_string();
    EXPECT_TRUE(idx->indices == s.expected_indices(0));
    EXPECT_EQ(idx->palette, pal);
    EXPECT_EQ(idx->alpha[0], 0);
    EXPECT_EQ(idx->alpha[1], 255);
    // The same level and input give the same bytes (the thread's compressor is reused).
    auto again = io::encode_rgba_png(s.rgba, level);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(slurp(r), std::string(again->begin(), again->end()));
  }
  EXPECT_LT(rgba_size[1], rgba_size[0] / 2);  // 0 is stored
  EXPECT_LE(rgba_size[12], rgba_size[1]);
  EXPECT_EQ(io::write_rgba_png(dir.file("c.png"), s.rgba, 99).ok(), true);  // clamped to 12
  EXPECT_EQ(fs::file_size(dir.file("c.png")), rgba_size[12]);
}

TEST(PngEncode, OnePixelAndEmptyImages) {
  TempDir dir;
  const Palette pal = test_palette();
  for (int level : {0, io::kPngFastLevel, io::kPngMaxLevel}) {
    SCOPED_TRACE("level " + std::to_string(level));
    const ImageRgba8 px(1, 1, {10, 20, 30, 40});
    ASSERT_TRUE(io::write_rgba_png(dir.file("p.png"), px, level).ok());
    auto back = test::read_png_rgba(dir.file("p.png"));
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    EXPECT_TRUE(*back == px);
    // One drawn pixel of index 0: index 1 becomes the background, 0 stays opaque.
    const ImageU8 idx(1, 1, 0), cov(1, 1, 1);
    ASSERT_TRUE(io::write_indexed_png(dir.file("i.png"), idx, &cov, pal, level).ok());
    auto ib = test::read_png_indexed(dir.file("i.png"));
    ASSERT_TRUE(ib.ok()) << ib.error().to_string();
    EXPECT_EQ(ib->indices.at(0, 0), 0);
    EXPECT_EQ(ib->alpha[0], 255);
    EXPECT_EQ(ib->alpha[1], 0);
  }
  EXPECT_FALSE(io::encode_rgba_png(ImageRgba8()).ok());
  EXPECT_FALSE(io::encode_indexed_png(ImageU8(), nullptr, pal).ok());
  EXPECT_FALSE(io::write_rgba_png(dir.file("e.png"), ImageRgba8(0, 3)).ok());
  EXPECT_FALSE(fs::exists(dir.file("e.png")));
}

// The chunk layout: IHDR, PLTE and tRNS for palettes, IDAT split at the
// chunk limit (2^31 - 1 in files; lowered here), IEND; every CRC right.
TEST(PngEncode, ChunksAndIdatSplit) {
  TempDir dir;
  const SheetLike s(120, 90);
  auto rgba = io::encode_rgba_png(s.rgba, io::kPngFastLevel);
  ASSERT_TRUE(rgba.ok());
  EXPECT_EQ(chunk_types(*rgba), (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  auto idx = io::encode_indexed_png(s.index, &s.coverage, test_palette(), io::kPngFastLevel);
  ASSERT_TRUE(idx.ok());
  EXPECT_EQ(chunk_types(*idx), (std::vector<std::string>{"IHDR", "PLTE", "tRNS", "IDAT", "IEND"}));

  io::PngEncodeInput in;
  in.width = uint32_t(s.rgba.width());
  in.height = uint32_t(s.rgba.height());
  in.fill_ctx = &s.rgba;
  in.fill_row = [](const void* ctx, uint32_t y, uint8_t* dst) {
    const auto& img = *static_cast<const ImageRgba8*>(ctx);
    std::memcpy(dst, img.row(int(y)), size_t(img.width()) * 4);
  };
  in.level = io::kPngFastLevel;
  in.idat_max = 997;
  auto split = io::encode_png(in);
  ASSERT_TRUE(split.ok());
  size_t largest = 0;
  const auto types = chunk_types(*split, &largest);
  EXPECT_GT(std::count(types.begin(), types.end(), "IDAT"), 2);
  EXPECT_EQ(largest, 997u);
  EXPECT_EQ(types.back(), "IEND");
  write_bytes(dir.file("split.png"), *split);
  auto back = test::read_png_rgba(dir.file("split.png"));
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_TRUE(*back == s.rgba);

  in.fill_row = nullptr;  // no pixel source: an error, not a crash
  EXPECT_FALSE(io::encode_png(in).ok());
  in.fill_row = [](const void*, uint32_t, uint8_t*) {};
  in.width = io::kPngMaxSide + 1;
  EXPECT_FALSE(io::encode_png(in).ok());
}

// A sheet larger than any buffer the encoder kept before (13 MB of RGBA
// rows), then a small one on the same thread: both exact.
TEST(PngEncode, LargeSheetThenSmall) {
  TempDir dir;
  const SheetLike big(4100, 800), small(50, 40);
  for (const SheetLike* s : {&big, &small}) {
    ASSERT_TRUE(io::write_rgba_png(dir.file("r.png"), s->rgba, io::kPngFastLevel).ok());
    ASSERT_TRUE(io::write_indexed_png(dir.file("i.png"), s->index, &s->coverage, test_palette(),
                                      io::kPngFastLevel).ok());
    auto back = test::read_png_rgba(dir.file("r.png"));
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    EXPECT_TRUE(*back == s->rgba);
    auto idx = test::read_png_indexed(dir.file("i.png"));
    ASSERT_TRUE(idx.ok()) << idx.error().to_string();
    EXPECT_TRUE(idx->indices == s->expected_indices(0));
  }
}

TEST(Png, RgbaReadMatchesOpenImageIoForEveryLayout) {
  TempDir dir;
  const int w = 7, h = 5;
  struct Layout { const char* name; png_uint_32 format; int channels; };
  const Layout layouts[] = {{"grey", PNG_FORMAT_GRAY, 1}, {"grey_alpha", PNG_FORMAT_GA, 2},
                            {"rgb", PNG_FORMAT_RGB, 3}, {"rgba", PNG_FORMAT_RGBA, 4}};
  for (const Layout& l : layouts) {
    std::vector<uint8_t> px(size_t(w) * h * l.channels);
    for (size_t i = 0; i < px.size(); ++i) px[i] = uint8_t(i * 37 + 11);
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    img.width = w;
    img.height = h;
    img.format = l.format;
    const std::string path = dir.file(std::string(l.name) + ".png");
    ASSERT_TRUE(png_image_write_to_file(&img, path.c_str(), 0, px.data(), 0, nullptr)) << l.name;
    auto back = test::read_png_rgba(path);
    ASSERT_TRUE(back.ok()) << l.name << ": " << back.error().to_string();
    const uint8_t* p = px.data() + 3 * l.channels;  // pixel (3, 0)
    const Rgba8 want = l.channels <= 2 ? Rgba8{p[0], p[0], p[0], l.channels == 2 ? p[1] : uint8_t(255)}
                                       : Rgba8{p[0], p[1], p[2], l.channels == 4 ? p[3] : uint8_t(255)};
    EXPECT_EQ(back->at(3, 0), want) << l.name;
  }
  // Colour-mapped with tRNS: palette expanded, alpha from tRNS.
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = w;
  img.height = h;
  img.format = PNG_FORMAT_RGBA_COLORMAP;
  img.colormap_entries = 4;
  const uint8_t cmap[16] = {10, 20, 30, 0, 40, 50, 60, 128, 70, 80, 90, 255, 1, 2, 3, 255};
  std::vector<uint8_t> idx(size_t(w) * h);
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = uint8_t(i % 4);
  const std::string path = dir.file("cmap.png");
  ASSERT_TRUE(png_image_write_to_file(&img, path.c_str(), 0, idx.data(), 0, cmap));
  auto back = test::read_png_rgba(path);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_EQ(back->at(1, 0), (Rgba8{40, 50, 60, 128}));
}

TEST(Png, EmptyImageAndMismatchedCoverageAreErrors) {
  TempDir dir;
  EXPECT_FALSE(io::write_rgba_png(dir.file("e.png"), ImageRgba8{}, 6).ok());
  EXPECT_FALSE(io::write_indexed_png(dir.file("e.png"), ImageU8{}, nullptr, test_palette(), 6).ok());
  ImageU8 idx(4, 4), cov(4, 3);
  EXPECT_FALSE(io::write_indexed_png(dir.file("e.png"), idx, &cov, test_palette(), 6).ok());
  EXPECT_TRUE(dir.names().empty());
}

// ---------------------------------------------------------------- atomic files

TEST(AtomicFile, WritesBytesAndLeavesNoTemp) {
  TempDir dir;
  const std::string path = dir.file("out.bin");
  const std::vector<uint8_t> bytes = {1, 2, 3, 250};
  ASSERT_TRUE(io::write_file_atomic(path, bytes).ok());
  EXPECT_EQ(slurp(path), std::string("\x01\x02\x03\xfa", 4));
  EXPECT_EQ(dir.names(), std::vector<std::string>{"out.bin"});
}

// A write that fails part-way (here the file size limit, EFBIG, in a child
// process so the limit binds nothing else) keeps the previous file, removes
// the temporary and names the target and the errno text.
TEST(AtomicFile, FailedWriteKeepsPreviousFileAndRemovesTemp) {
  TempDir dir;
  const std::string path = dir.file("keep.txt");
  std::ofstream(path) << "previous";
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // EFBIG from write(2) instead of the signal
    rlimit lim{100, 100};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    const std::vector<uint8_t> big(5000, 7);
    core::Status st = io::write_file_atomic(path, big);
    const std::string msg = st ? "ok" : st.error().file + "|" + st.error().message;
    (void)!::write(pipefd[1], msg.data(), msg.size());
    ::_exit(0);
  }
  ::close(pipefd[1]);
  std::string msg;
  char buf[512];
  for (ssize_t n; (n = ::read(pipefd[0], buf, sizeof buf)) > 0;) msg.append(buf, size_t(n));
  ::close(pipefd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_EQ(msg.substr(0, msg.find('|')), path) << msg;  // names the target, not the temp
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
  EXPECT_EQ(slurp(path), "previous");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"keep.txt"});
}

// An uncommitted group touches no target and leaves no temporary; commit
// puts every file in place.
TEST(AtomicFile, GroupCommitsAllOrLeavesNoTrace) {
  TempDir dir;
  std::ofstream(dir.file("a")) << "old a";
  const std::vector<uint8_t> x = {'n', 'e', 'w'};
  {
    io::AtomicGroup g;
    ASSERT_TRUE(g.add(dir.file("a"), x).ok());
    ASSERT_TRUE(g.add(dir.file("b"), x).ok());
    EXPECT_EQ(dir.names().size(), 3u);  // a + two temporaries
  }
  EXPECT_EQ(dir.names(), std::vector<std::string>{"a"});
  EXPECT_EQ(slurp(dir.file("a")), "old a");
  io::AtomicGroup g;
  ASSERT_TRUE(g.add(dir.file("a"), x).ok());
  ASSERT_TRUE(g.add(dir.file("b"), x).ok());
  ASSERT_TRUE(g.commit().ok());
  auto names = dir.names();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(slurp(dir.file("a")), "new");
}

// Class 9: temporaries of dead processes go on the next run into the folder;
// those of live processes and other dot files stay.
TEST(AtomicFile, StaleTempsOfDeadProcessesAreRemoved) {
  TempDir dir;
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ASSERT_GT(dead, 0);
  ::waitpid(dead, nullptr, 0);
  const std::string mine = std::to_string(::getpid());
  const std::vector<std::string> stale = {".s.png.tmp-" + std::to_string(dead) + "-0",
                                          ".s.json.tmp-" + std::to_string(dead) + "-17"};
  const std::vector<std::string> kept = {".s.png.tmp-" + mine + "-3", ".notes.tmp-x-1", ".tmp-1-1x",
                                         "s.png.tmp-" + std::to_string(dead) + "-0"};
  for (const auto& n : stale) std::ofstream(dir.file(n)) << "x";
  for (const auto& n : kept) std::ofstream(dir.file(n)) << "x";
  EXPECT_EQ(io::remove_stale_temps(dir.file("")), 2);
  for (const auto& n : stale) EXPECT_FALSE(fs::exists(dir.file(n))) << n;
  for (const auto& n : kept) EXPECT_TRUE(fs::exists(dir.file(n))) << n;
}

// Class 10: a symlink planted at every temporary name this process can pick
// next is never followed; the file it points to is untouched.
TEST(AtomicFile, PlantedSymlinksAtTempNamesAreNotFollowed) {
  TempDir dir;
  const std::string victim = dir.file("../cvrsplat_victim_" + std::to_string(::getpid()));
  std::ofstream(victim) << "precious";
  const std::string mine = std::to_string(::getpid());
  for (int k = 0; k < 4000; ++k)
    fs::create_symlink(victim, dir.file(".out.bin.tmp-" + mine + "-" + std::to_string(k)));
  const std::vector<uint8_t> bytes = {'e', 'v', 'i', 'l'};
  core::Status st = io::write_file_atomic(dir.file("out.bin"), bytes);
  EXPECT_FALSE(st.ok());  // every name it may take is taken: refused, not followed
  EXPECT_EQ(slurp(victim), "precious");
  for (int k = 0; k < 4000; ++k) fs::remove(dir.file(".out.bin.tmp-" + mine + "-" + std::to_string(k)));
  ASSERT_TRUE(io::write_file_atomic(dir.file("out.bin"), bytes).ok());
  EXPECT_EQ(slurp(victim), "precious");
  EXPECT_EQ(slurp(dir.file("out.bin")), "evil");
  fs::remove(victim);
}

TEST(AtomicFile, MissingFolderNamesThePath) {
  TempDir dir;
  const std::string missing = dir.file("no/such/folder/out.png");
  auto st = io::write_rgba_png(missing, ImageRgba8(2, 2), 6);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().kind, core::ErrorKind::io);  // every write failure is the file system's
  EXPECT_EQ(st.error().file, missing);
  EXPECT_NE(st.error().to_string().find(missing), std::string::npos);
  EXPECT_TRUE(dir.names().empty());
}

TEST(AtomicFile, FolderThatIsAFileNamesThePath) {
  // Unwritable even for root (tests run as root in CI): a path component is a file.
  TempDir dir;
  std::ofstream(dir.file("plain")) << "x";
  const std::string bad = dir.file("plain/out.png");
  auto st = io::write_indexed_png(bad, ImageU8(2, 2), nullptr, test_palette(), 6);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().file, bad);
  EXPECT_EQ(dir.names(), std::vector<std::string>{"plain"});
}

TEST(AtomicFile, ReadOnlyFolderNamesThePath) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
  TempDir dir;
  fs::create_directory(dir.file("ro"));
  fs::permissions(dir.file("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  const std::string ro = dir.file("ro/out.png");
  auto st = io::write_indexed_png(ro, ImageU8(2, 2), nullptr, test_palette(), 6);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().file, ro);
}

TEST(AtomicFile, TargetIsADirectoryIsAnError) {
  TempDir dir;
  fs::create_directory(dir.file("d"));
  auto st = io::write_file_atomic(dir.file("d"), std::vector<uint8_t>{1});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().file, dir.file("d"));
  EXPECT_EQ(dir.names(), std::vector<std::string>{"d"});
}

TEST(AtomicFile, RefusesToOverwriteTheInput) {
  TempDir dir;
  const std::string in = dir.file("in.png");
  std::ofstream(in) << "x";
  EXPECT_FALSE(io::check_not_input(in, in).ok());
  const std::string dotted = dir.file("./sub/../in.png");
  EXPECT_FALSE(io::check_not_input(dotted, in).ok());
  fs::create_hard_link(in, dir.file("link.png"));
  EXPECT_FALSE(io::check_not_input(dir.file("link.png"), in).ok());
  EXPECT_TRUE(io::check_not_input(dir.file("out.png"), in).ok());
}

// ---------------------------------------------------------------- SHA-256

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(io::sha256_hex(std::string_view("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(io::sha256_hex(std::string_view("")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(io::sha256_hex(std::string_view("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, FileMatchesBytesAcrossBlocks) {
  TempDir dir;
  std::vector<uint8_t> big(200000);
  for (size_t i = 0; i < big.size(); ++i) big[i] = uint8_t(i * 31 + (i >> 9));
  ASSERT_TRUE(io::write_file_atomic(dir.file("big"), big).ok());
  auto h = io::sha256_file(dir.file("big"));
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(*h, io::sha256_hex(big));
  // One million 'a': the FIPS 180-2 long vector.
  std::string a(1000000, 'a');
  std::ofstream(dir.file("a")) << a;
  EXPECT_EQ(*io::sha256_file(dir.file("a")),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  auto missing = io::sha256_file(dir.file("nope"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, dir.file("nope"));
}
