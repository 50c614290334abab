// RGBA images written as palette PNGs (io/png_io.h, sheet/sheet_meta.h
// encode_layer): every written file is read back by test::read_png_rgba
// (libpng, checked pixel for pixel against OpenImageIO) and must equal the
// RGBA image in memory; the colour type and the tRNS length are read from
// the bytes. Boundaries: 256 and 257 distinct values, the transparent index
// drawn, 1x1, the material path (palette when its shades fit) and --png-rgba staying truecolour.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/cvr_read.h"
#include "io/png_io.h"
#include "render/render.h"
#include "sheet/sheet.h"
#include "sheet/sheet_meta.h"
#include "tests/png_check.h"
#include "testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;
using io::Palette;
using render::ImageRgba8;
using render::ImageU8;
using render::Rgba8;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(test::binary_dir()) / "test_png_palette_tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// The colour type (IHDR) and the data lengths of PLTE and tRNS (-1: absent).
struct Chunks {
  int colour_type = -1, plte = -1, trns = -1;
};
Chunks chunks_of(const std::vector<uint8_t>& png) {
  Chunks c;
  if (png.size() < 33) return c;
  c.colour_type = png[25];
  for (size_t at = 8; at + 12 <= png.size();) {
    const uint32_t n = be32(&png[at]);
    const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
    if (type == "PLTE") c.plte = int(n);
    if (type == "tRNS") c.trns = int(n);
    at += 12 + n;
  }
  return c;
}

std::vector<uint8_t> slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Writes BYTES to DIR/NAME and requires the decoded file to equal WANT.
void expect_decodes_to(const fs::path& dir, const std::string& name, const std::vector<uint8_t>& bytes,
                       const ImageRgba8& want) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  auto back = test::read_png_rgba(p.string());
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_TRUE(*back == want) << name;
}

Palette ramp_palette() {
  Palette p{};
  for (int i = 0; i < 256; ++i) p[i] = {uint8_t(i), uint8_t(255 - i), uint8_t((i * 7) & 255)};
  return p;
}

// The palette path's image of INDEX under COVERAGE (render.h resolve_frame).
ImageRgba8 resolve(const ImageU8& index, const ImageU8& coverage, const Palette& pal) {
  ImageRgba8 out(index.width(), index.height());
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x)
      if (coverage.at(x, y)) {
        const auto& c = pal[index.at(x, y)];
        out.at(x, y) = {c[0], c[1], c[2], 255};
      }
  return out;
}

// A twin whose drawn pixels use indices FIRST..FIRST+N-1 (one pixel each,
// row-major), on a W×H field with the rest undrawn.
struct Twin {
  ImageU8 index, coverage;
  ImageRgba8 rgba;
  Twin(int w, int h, int first, int n, const Palette& pal) : index(w, h, 0x77), coverage(w, h, 0) {
    for (int i = 0; i < n; ++i) {
      index.at(i % w, i / w) = uint8_t(first + i);
      coverage.at(i % w, i / w) = 1;
    }
    rgba = resolve(index, coverage, pal);
  }
};

TEST(PngPalette, TwinWritesTheIndicesWithABlackTransparentEntry) {
  const fs::path d = temp_dir("twin");
  const Palette pal = ramp_palette();  // entry 0 is not black: the background must still decode to 0,0,0,0
  const Twin t(40, 30, 1, 200, pal);
  for (int level : {0, io::kPngFastLevel, 9}) {
    auto png = io::encode_rgba_png_as_palette(t.rgba, {t.index, t.coverage, pal}, level);
    ASSERT_TRUE(png.ok()) << png.error().to_string();
    const Chunks c = chunks_of(*png);
    EXPECT_EQ(c.colour_type, 3);
    EXPECT_EQ(c.trns, 1);  // only the transparent index 0; the opaque rest is left out
    expect_decodes_to(d, "twin" + std::to_string(level) + ".png", *png, t.rgba);
  }
}

TEST(PngPalette, DrawnIndexZeroMovesTheTransparentEntry) {
  const fs::path d = temp_dir("zero");
  const Palette pal = ramp_palette();
  const Twin t(16, 16, 0, 3, pal);  // indices 0, 1, 2 drawn: 3 is the first free one
  auto png = io::encode_rgba_png_as_palette(t.rgba, {t.index, t.coverage, pal});
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(chunks_of(*png).colour_type, 3);
  EXPECT_EQ(chunks_of(*png).trns, 4);
  expect_decodes_to(d, "zero.png", *png, t.rgba);
  EXPECT_EQ(t.rgba.at(0, 0), (Rgba8{0, 255, 0, 255}));  // drawn index 0 stays its colour
}

// 255 drawn indices + the background: 256 values, palette. All 256 drawn:
// 257 values (no entry is left for the background), RGBA.
TEST(PngPalette, TwinBoundary256And257Values) {
  const fs::path d = temp_dir("boundary");
  const Palette pal = ramp_palette();
  const Twin fits(20, 20, 1, 255, pal), over(20, 20, 0, 256, pal);
  auto a = io::encode_rgba_png_as_palette(fits.rgba, {fits.index, fits.coverage, pal});
  auto b = io::encode_rgba_png_as_palette(over.rgba, {over.index, over.coverage, pal});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(chunks_of(*a).colour_type, 3);
  EXPECT_EQ(chunks_of(*b).colour_type, 6);
  expect_decodes_to(d, "fits.png", *a, fits.rgba);
  expect_decodes_to(d, "over.png", *b, over.rgba);
}

// N distinct values, translucent ones among the first: the counted palette.
ImageRgba8 distinct(int n, int w, int h) {
  ImageRgba8 img(w, h);
  for (int i = 0; i < w * h; ++i) {
    const int k = i % n;  // 0 is {0,0,0,0}
    img.at(i % w, i / w) = {uint8_t(k), uint8_t(k * 3), uint8_t(k >> 8), uint8_t(k < 10 ? k * 20 : 255)};
  }
  return img;
}

TEST(PngPalette, CountedBoundary256And257Values) {
  const fs::path d = temp_dir("counted");
  const ImageRgba8 fits = distinct(256, 37, 29), over = distinct(257, 37, 29);
  auto a = io::encode_rgba_png_counted(fits);
  auto b = io::encode_rgba_png_counted(over);
  ASSERT_TRUE(a.ok() && b.ok());
  const Chunks ca = chunks_of(*a);
  EXPECT_EQ(ca.colour_type, 3);
  EXPECT_EQ(ca.plte, 256 * 3);
  EXPECT_EQ(ca.trns, 10);  // entries 0..9 are translucent, the rest opaque
  EXPECT_EQ(chunks_of(*b).colour_type, 6);
  expect_decodes_to(d, "fits.png", *a, fits);
  expect_decodes_to(d, "over.png", *b, over);
  // Two values, a colour kept under zero alpha: PLTE of 2 entries.
  ImageRgba8 two(5, 3, {9, 8, 7, 0});
  two.at(4, 2) = {0, 0, 0, 60};
  auto c = io::encode_rgba_png_counted(two);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(chunks_of(*c).plte, 6);
  EXPECT_EQ(chunks_of(*c).trns, 2);
  expect_decodes_to(d, "two.png", *c, two);
  // Opaque only: no tRNS at all.
  auto e = io::encode_rgba_png_counted(ImageRgba8(4, 4, {1, 2, 3, 255}));
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(chunks_of(*e).trns, -1);
  expect_decodes_to(d, "opaque.png", *e, ImageRgba8(4, 4, {1, 2, 3, 255}));
}

TEST(PngPalette, OnePixelAndErrors) {
  const fs::path d = temp_dir("one");
  const Palette pal = ramp_palette();
  for (int drawn : {0, 1}) {
    const Twin t(1, 1, 5, drawn, pal);
    auto png = io::encode_rgba_png_as_palette(t.rgba, {t.index, t.coverage, pal});
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(chunks_of(*png).colour_type, 3);
    expect_decodes_to(d, "twin" + std::to_string(drawn) + ".png", *png, t.rgba);
    auto counted = io::encode_rgba_png_counted(t.rgba);
    ASSERT_TRUE(counted.ok());
    EXPECT_EQ(chunks_of(*counted).colour_type, 3);
    expect_decodes_to(d, "counted" + std::to_string(drawn) + ".png", *counted, t.rgba);
  }
  const Twin t(4, 4, 1, 3, pal);
  const ImageU8 small(4, 3);
  EXPECT_FALSE(io::encode_rgba_png_as_palette(t.rgba, {small, t.coverage, pal}).ok());
  EXPECT_FALSE(io::encode_rgba_png_as_palette(t.rgba, {t.index, small, pal}).ok());
  EXPECT_FALSE(io::encode_rgba_png_as_palette(ImageRgba8(), {small, small, pal}).ok());
  EXPECT_FALSE(io::encode_rgba_png_counted(ImageRgba8(0, 2)).ok());
}

// ---------------------------------------------------------------- sheets

// The colour type a layer must have without --png-rgba, from its pixels counted here
// independently of the writer: palette (3) up to 256 distinct RGBA values, else RGBA (6).
int type_for(const ImageRgba8& image) {
  std::set<uint32_t> values;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Rgba8 p = image.at(x, y);
      values.insert(uint32_t(p.r) | uint32_t(p.g) << 8 | uint32_t(p.b) << 16 | uint32_t(p.a) << 24);
    }
  return values.size() <= 256 ? 3 : 6;
}

core::Model load_golden(const std::string& name) {
  auto m = core::load_cvr(test::source_dir() + "/golden/inputs/" + name);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().to_string());
  return m.ok() ? std::move(*m) : core::Model{};
}

// Writes SHEET with every layer and checks each PNG against the sheet in
// memory, its colour type and its JSON's meta.format.
void expect_sheet_files(const sheet::Sheet& s, const sheet::SheetSpec& spec, const fs::path& dir,
                        int unit_type, int shadow_type, int composite_type) {
  sheet::SheetMeta meta;
  meta.name = "s";
  auto written = sheet::write_sheet_files(s, spec, meta, dir.string(), io::kPngFastLevel);
  ASSERT_TRUE(written.ok()) << written.error().to_string();
  struct Layer {
    const char* suffix;
    const ImageRgba8* want;
    int type;
  };
  for (const Layer& l : {Layer{"", &s.rgba, unit_type}, Layer{"_shadow", &s.shadow, shadow_type},
                         Layer{"_composite", &s.composite, composite_type}}) {
    SCOPED_TRACE(std::string("layer s") + l.suffix);
    const fs::path png = dir / (std::string("s") + l.suffix + ".png");
    const std::vector<uint8_t> bytes = slurp(png);
    EXPECT_EQ(chunks_of(bytes).colour_type, l.type);
    auto back = test::read_png_rgba(png.string());
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    EXPECT_TRUE(*back == *l.want);
    const std::vector<uint8_t> json = slurp(dir / (std::string("s") + l.suffix + ".json"));
    const auto doc = nlohmann::json::parse(json.begin(), json.end());
    EXPECT_EQ(doc["meta"]["format"], l.type == 3 ? "INDEXED" : "RGBA8888");
  }
}

TEST(PngPalette, SheetLayersOfBothColourPaths) {
  const core::Model model = load_golden("turret.cvr");
  const render::Scene scene = render::Scene::of(model);
  sheet::SheetSpec spec;
  spec.composite = true;
  const fs::path root = fs::path(test::binary_dir()) / "test_png_palette_tmp";  // temp_dir's
  {
    SCOPED_TRACE("palette path");
    const sheet::Sheet s = test::made_sheet(scene, spec);
    EXPECT_TRUE(s.index.empty());  // the unit's palette is counted, no indices needed
    expect_sheet_files(s, spec, temp_dir("palette"), 3, 3, 3);
  }
  {
    SCOPED_TRACE("palette path, --png-rgba");
    spec.png_rgba = true;
    const sheet::Sheet s = test::made_sheet(scene, spec);
    expect_sheet_files(s, spec, temp_dir("rgba"), 6, 6, 6);
    for (const char* layer : {"s.png", "s_shadow.png", "s_composite.png"})
      EXPECT_LT(fs::file_size(root / "palette" / layer), fs::file_size(root / "rgba" / layer)) << layer;
  }
  {
    SCOPED_TRACE("material path");
    spec.png_rgba = false;
    spec.view.colour = render::ColourPath::material;
    const sheet::Sheet s = test::made_sheet(scene, spec);
    // A 16-bit unit is counted like any other: the turret's few material shades fit a palette.
    EXPECT_EQ(type_for(s.rgba), 3);
    expect_sheet_files(s, spec, temp_dir("material"), type_for(s.rgba), 3, type_for(s.composite));
  }
}

// The real sheets of the benchmark (VI.cvr: 58 objects, 96 % transparent;
// Ni.cvr), every layer read back; skipped without the game folder.
TEST(PngPalette, RealSheetsDecodeToTheirPixels) {
  if (test::smac_dir().empty()) GTEST_SKIP() << "real data absent (../shared/testdata/smac)";
  int done = 0;
  for (const char* name : {"VI.cvr", "Ni.cvr"}) {
    const std::string path = test::find_ci(test::smac_dir(), name);
    if (path.empty()) continue;
    SCOPED_TRACE(name);
    auto model = core::load_cvr(path);
    ASSERT_TRUE(model.ok()) << model.error().to_string();
    const render::Scene scene = render::Scene::of(*model);
    sheet::SheetSpec spec;
    spec.composite = true;
    const sheet::Sheet s = test::made_sheet(scene, spec, name);
    expect_sheet_files(s, spec, temp_dir(std::string("real_") + name), 3, 3, 3);
    ++done;
  }
  if (done == 0) GTEST_SKIP() << "VI.cvr and Ni.cvr absent from " << test::smac_dir();
}

// `render`: the palette path's image is a palette PNG, the material path's one when its
// values fit, --png-rgba writes RGBA; the palette one decodes to what --png-rgba wrote.
// `sheet` likewise.
TEST(PngPalette, RenderCommandColourTypes) {
  const fs::path d = temp_dir("render");
  const std::string in = test::source_dir() + "/golden/inputs/turret.cvr";
  struct Case {
    const char* name;
    const char* args;
    int type;  // 0: palette if its pixels fit one (type_for)
  };
  for (const Case& c : {Case{"pal.png", "", 3}, Case{"rgba.png", "--png-rgba", 6},
                        Case{"mat.png", "--color material", 0}, Case{"mat_rgba.png", "--color material --png-rgba", 6}}) {
    const auto run = test::run_command(std::string(CVRSPLAT_EXE) + " render " + in + " --zoom 16 " + c.args + " -o " +
                                       (d / c.name).string());
    ASSERT_EQ(run.code, 0) << run.out;
    auto back = test::read_png_rgba((d / c.name).string());
    ASSERT_TRUE(back.ok()) << c.name;
    EXPECT_EQ(chunks_of(slurp(d / c.name)).colour_type, c.type ? c.type : type_for(*back)) << c.name;
  }
  auto pal = test::read_png_rgba((d / "pal.png").string());
  auto rgba = test::read_png_rgba((d / "rgba.png").string());
  ASSERT_TRUE(pal.ok() && rgba.ok());
  EXPECT_TRUE(*pal == *rgba);
  auto mat = test::read_png_rgba((d / "mat.png").string());
  auto mat_rgba = test::read_png_rgba((d / "mat_rgba.png").string());
  ASSERT_TRUE(mat.ok() && mat_rgba.ok());
  EXPECT_TRUE(*mat == *mat_rgba);
  // `sheet` takes the switch too (unit and units share its option code, cli/cmd_unit.cpp).
  for (const char* args : {"", " --png-rgba"}) {
    const fs::path out = d / (*args ? "sheet_rgba" : "sheet_pal");
    const auto run = test::run_command(std::string(CVRSPLAT_EXE) + " sheet -q " + in + args + " -o " + out.string());
    ASSERT_EQ(run.code, 0) << run.out;
    EXPECT_EQ(chunks_of(slurp(out / "turret.png")).colour_type, *args ? 6 : 3) << args;
  }
  auto a = test::read_png_rgba((d / "sheet_pal" / "turret.png").string());
  auto b = test::read_png_rgba((d / "sheet_rgba" / "turret.png").string());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b);
}

}  // namespace
}  // namespace cvrsplat
