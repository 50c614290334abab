// Sprite sheets: the JSON agrees with the PNG, cells equal direct renders at
// the anchor, packed equals grid, the shadow falls below-left, an assembly
// is the union of its parts, recipes and --part parse (render/sheet*.h).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/cvr_read.h"
#include "io/png_io.h"
#include "tests/png_check.h"
#include "sheet/recipe.h"
#include "render/render.h"
#include "render/shadow.h"
#include "sheet/sheet.h"
#include "sheet/sheet_meta.h"
#include "testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;
using sheet::Sheet;
using sheet::SheetSpec;
using test::made_sheet;

std::string golden(const std::string& name) {
  return test::source_dir() + "/golden/inputs/" + name;
}

core::Model load(const std::string& name) {
  auto m = core::load_cvr(golden(name));
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().to_string());
  return m.ok() ? std::move(*m) : core::Model{};
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(test::binary_dir()) / "test_sheet_tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The cell pixel (cx, cy) of a frame in a sheet image, transparent outside its trimmed rectangle.
render::Rgba8 cell_pixel(const render::ImageRgba8& img, const sheet::SheetCell& c, int cx, int cy) {
  const int x = cx - c.trim_x, y = cy - c.trim_y;
  if (x < 0 || y < 0 || x >= c.w || y >= c.h) return {};
  return img.at(c.x + x, c.y + y);
}

TEST(Sheet, JsonAgreesWithPng) {
  const core::Model model = load("turret.cvr");
  const render::Scene scene = render::Scene::of(model);
  for (sheet::SheetLayout layout : {sheet::SheetLayout::grid, sheet::SheetLayout::packed}) {
    SheetSpec spec;
    spec.layout = layout;
    spec.shadow = true;
    const Sheet sheet = made_sheet(scene, spec);
    ASSERT_EQ(sheet.cells.size(), 8u * model.frames);
    const fs::path dir = temp_dir(layout == sheet::SheetLayout::grid ? "json_grid" : "json_packed");
    sheet::SheetMeta meta;
    meta.name = "turret";
    auto written = sheet::write_sheet_files(sheet, spec, meta, dir.string(), 1);
    ASSERT_TRUE(written.ok()) << written.error().to_string();
    auto png = test::read_png_rgba((dir / "turret.png").string());
    ASSERT_TRUE(png.ok());
    std::ifstream in(dir / "turret.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto& m = j["meta"];
    EXPECT_EQ(m["image"], "turret.png");
    EXPECT_EQ(m["size"]["w"], png->width());
    EXPECT_EQ(m["size"]["h"], png->height());
    const int ax = m["cvrsplat"]["anchor"]["x"], ay = m["cvrsplat"]["anchor"]["y"];
    EXPECT_EQ(m["frameTags"].size(), 8u);
    EXPECT_EQ(m["cvrsplat"]["facings"][0]["front_points"], "S");
    EXPECT_EQ(m["cvrsplat"]["facings"][2]["front_points"], "W");
    ASSERT_EQ(j["frames"].size(), sheet.cells.size());
    // Every opaque pixel of the PNG lies in exactly one frame rectangle.
    render::ImageU8 owner(png->width(), png->height(), 0);
    size_t i = 0;
    for (const auto& [name, f] : j["frames"].items()) {
      const sheet::SheetCell& c = sheet.cells[i++];
      EXPECT_EQ(name, sheet::frame_name("turret", c.facing, c.frame));
      const int x = f["frame"]["x"], y = f["frame"]["y"], w = f["frame"]["w"], h = f["frame"]["h"];
      EXPECT_GE(x, 0);
      EXPECT_GE(y, 0);
      EXPECT_LE(x + w, png->width());
      EXPECT_LE(y + h, png->height());
      EXPECT_FALSE(f["rotated"].get<bool>());
      const int sw = f["sourceSize"]["w"], sh = f["sourceSize"]["h"];
      EXPECT_EQ(sw, sheet.cell.width);
      EXPECT_EQ(sh, sheet.cell.height);
      EXPECT_EQ(f["spriteSourceSize"]["w"], w);
      EXPECT_EQ(f["spriteSourceSize"]["h"], h);
      EXPECT_LE(int(f["spriteSourceSize"]["x"]) + w, sw);
      EXPECT_LE(int(f["spriteSourceSize"]["y"]) + h, sh);
      EXPECT_DOUBLE_EQ(f["pivot"]["x"].get<double>() * sw, ax);
      EXPECT_DOUBLE_EQ(f["pivot"]["y"].get<double>() * sh, ay);
      EXPECT_EQ(f["anchor"], f["pivot"]);
      for (int yy = y; yy < y + h; ++yy)
        for (int xx = x; xx < x + w; ++xx) ++owner.at(xx, yy);
    }
    for (int y = 0; y < png->height(); ++y)
      for (int x = 0; x < png->width(); ++x) {
        ASSERT_LE(owner.at(x, y), 1) << "frames overlap at " << x << "," << y;
        if (png->at(x, y).a) {
          ASSERT_EQ(owner.at(x, y), 1) << "pixel outside every frame";
        }
      }
    // The shadow layer has its own JSON naming its PNG, with the same frames.
    std::ifstream ins(dir / "turret_shadow.json");
    const nlohmann::json js = nlohmann::json::parse(ins);
    EXPECT_EQ(js["meta"]["image"], "turret_shadow.png");
    EXPECT_EQ(js["frames"], j["frames"]);
  }
}

// A cell of the sheet equals rendering that view into a canvas of the cell
// size with the anchor as the scene origin: the pivot is the anchor.
TEST(Sheet, CellsAreDirectRendersAtTheAnchor) {
  const core::Model model = load("turret.cvr");
  const render::Scene scene = render::Scene::of(model);
  SheetSpec spec;
  spec.padding = 0;
  spec.view.zoom = 8;
  const Sheet sheet = made_sheet(scene, spec);
  for (const sheet::SheetCell& c : sheet.cells) {
    render::ViewSpec v = spec.view;
    v.facing = c.facing;
    v.frame = c.frame;
    v.canvas = sheet.cell;
    const render::Frame f = render::render_view(scene, v);
    EXPECT_EQ(f.clip.clipped, 0u) << "the cell is too small at facing " << c.facing;
    for (int y = 0; y < sheet.cell.height; ++y)
      for (int x = 0; x < sheet.cell.width; ++x)
        ASSERT_EQ(sheet.rgba.at(c.x + x, c.y + y), f.rgba.at(x, y))
            << "facing " << c.facing << " frame " << c.frame << " at " << x << "," << y;
  }
}

TEST(Sheet, PackedEqualsGridCellForCell) {
  const core::Model model = load("islands.cvr");
  const render::Scene scene = render::Scene::of(model);
  SheetSpec spec;
  spec.composite = true;
  const Sheet grid = made_sheet(scene, spec);
  spec.layout = sheet::SheetLayout::packed;
  const Sheet packed = made_sheet(scene, spec);
  ASSERT_EQ(grid.cell, packed.cell);
  EXPECT_LT(int64_t(packed.width) * packed.height, int64_t(grid.width) * grid.height);
  for (size_t i = 0; i < grid.cells.size(); ++i) {
    EXPECT_TRUE(packed.cells[i].trimmed);
    for (int y = 0; y < grid.cell.height; ++y)
      for (int x = 0; x < grid.cell.width; ++x) {
        ASSERT_EQ(cell_pixel(grid.rgba, grid.cells[i], x, y), cell_pixel(packed.rgba, packed.cells[i], x, y));
        ASSERT_EQ(cell_pixel(grid.composite, grid.cells[i], x, y),
                  cell_pixel(packed.composite, packed.cells[i], x, y));
      }
  }
}

TEST(Sheet, ShadowFallsBelowLeft) {
  for (const char* file : {"turret.cvr", "sphere.cvr", "cube.cvr"}) {
    const core::Model model = load(file);
    SheetSpec spec;
    spec.composite = true;
    spec.view.zoom = 16;
    const Sheet sheet = made_sheet(render::Scene::of(model), spec);
    for (const sheet::SheetCell& c : sheet.cells) {
      double ux = 0, uy = 0, sx = 0, sy = 0;
      int un = 0, sn = 0, shadow_under_unit = 0;
      for (int y = 0; y < c.h; ++y)
        for (int x = 0; x < c.w; ++x) {
          const bool unit = sheet.rgba.at(c.x + x, c.y + y).a != 0;
          const render::Rgba8 s = sheet.shadow.at(c.x + x, c.y + y);
          if (unit) { ux += x; uy += y; ++un; }
          if (s.a) {
            EXPECT_EQ(s, (render::Rgba8{0, 0, 0, spec.shadow_alpha}));
            sx += x; sy += y; ++sn;
            shadow_under_unit += unit;
          }
          // The composite is the unit where it is drawn, else the shadow.
          ASSERT_EQ(sheet.composite.at(c.x + x, c.y + y), unit ? sheet.rgba.at(c.x + x, c.y + y) : s);
        }
      ASSERT_GT(un, 0);
      ASSERT_GT(sn, 0);
      EXPECT_LT(sx / sn, ux / un - 1) << file << " facing " << c.facing << ": shadow not left";
      EXPECT_GT(sy / sn, uy / un + 1) << file << " facing " << c.facing << ": shadow not below";
      EXPECT_LT(shadow_under_unit, sn) << "some shadow must show beside the unit";
    }
  }
}

// The shadow vector is C⁻¹·(−1, 1, 1)/√3 (engine-details §4), whatever the
// shading light (engine-details §7: the game builds it from constants);
// ViewSpec::shadow_light replaces it.
TEST(Sheet, ShadowVectorIsTheCameraInverseOfTheBuiltinLight) {
  render::ViewSpec spec;
  const core::Vec3f v = render::shadow_vector(spec);
  EXPECT_NEAR(v[0], -0.577, 1e-3);
  EXPECT_NEAR(v[1], -0.211, 1e-3);
  EXPECT_NEAR(v[2], -0.789, 1e-3);
  for (const core::Vec3f& l : {render::kBuiltinLight, core::Vec3f{1, 0, 0}}) {
    spec.light = l;
    EXPECT_EQ(render::shadow_vector(spec), v);
  }
  spec.shadow_light = render::kBuiltinLight;
  EXPECT_EQ(render::shadow_vector(spec), v);
  spec.shadow_light = render::kShippedLight;
  const core::Vec3f w = render::shadow_vector(spec);
  EXPECT_GT(std::fabs(w[0] - v[0]), 0.1f);
  EXPECT_NEAR(std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), 1, 1e-6);  // C is a rotation
}

// The shadow mask of a real view does not change with the shading light.
TEST(Sheet, ShadowMaskIgnoresTheShadingLight) {
  const core::Model m = load("turret.cvr");
  const render::Scene scene = render::Scene::of(m);
  render::ViewSpec spec;
  spec.canvas = render::Canvas{200, 160, 100, 100};
  render::PreparedView pv;
  render::Frame a, b, c;
  render::prepare_shadow(scene, spec, *spec.canvas, pv);
  render::draw_shadow(pv, a);
  spec.light = render::kBuiltinLight;
  render::prepare_shadow(scene, spec, *spec.canvas, pv);
  render::draw_shadow(pv, b);
  EXPECT_TRUE(a.coverage == b.coverage);
  int drawn = 0;
  for (int y = 0; y < a.coverage.height(); ++y)
    for (int x = 0; x < a.coverage.width(); ++x) drawn += a.coverage.at(x, y);
  EXPECT_GT(drawn, 50);  // the turret at zoom 0 casts 76 px
  spec.shadow_light = render::kShippedLight;  // a steeper light: another shadow
  render::prepare_shadow(scene, spec, *spec.canvas, pv);
  render::draw_shadow(pv, c);
  EXPECT_FALSE(a.coverage == c.coverage);
}

// Two parts far apart: where only one part draws, the assembly shows that
// part's own render; where neither draws, nothing.
TEST(Sheet, AssemblyIsTheUnionOfItsParts) {
  const core::Model a = load("cube.cvr"), b = load("sphere.cvr");
  render::Scene both;
  both.parts.push_back(render::ScenePart{&a, nullptr, {-160, 0, 0}, -1, nullptr});
  both.parts.push_back(render::ScenePart{&b, nullptr, {160, 0, 40}, -1, nullptr});
  render::Scene only_a, only_b;
  only_a.parts = {both.parts[0]};
  only_b.parts = {both.parts[1]};
  SheetSpec spec;
  spec.padding = 0;
  spec.indexed = true;  // the scene's palette is the first part's: compare indices
  spec.facings = {0, 3};
  const Sheet s = made_sheet(both, spec), sa = made_sheet(only_a, spec),
              sb = made_sheet(only_b, spec);
  int from_a = 0, from_b = 0;
  for (size_t i = 0; i < s.cells.size(); ++i)
    for (int y = 0; y < s.cell.height; ++y)
      for (int x = 0; x < s.cell.width; ++x) {
        // (coverage, index) of a sheet at this cell pixel; (0, 0) outside its cell.
        auto at = [&](const Sheet& o) {
          const int ox = x - s.cell.ax + o.cell.ax, oy = y - s.cell.ay + o.cell.ay;
          if (ox < 0 || oy < 0 || ox >= o.cell.width || oy >= o.cell.height) return std::pair<int, int>{};
          const int sx = o.cells[i].x + ox, sy = o.cells[i].y + oy;
          return std::pair<int, int>{o.coverage.at(sx, sy), o.index.at(sx, sy)};
        };
        const auto pa = at(sa), pb = at(sb), p = at(s);
        if (pa.first && pb.first) continue;  // overlap: the nearer wins
        ASSERT_EQ(p, pa.first ? pa : pb) << "view " << i << " at " << x << "," << y;
        from_a += pa.first;
        from_b += pb.first;
      }
  EXPECT_GT(from_a, 0);
  EXPECT_GT(from_b, 0);
}

TEST(Sheet, FrameRangeAndFacings) {
  const core::Model model = load("turret.cvr");
  const render::Scene scene = render::Scene::of(model);
  SheetSpec spec;
  spec.facings = {0, 2, 4};
  spec.first_frame = 2;
  spec.last_frame = 5;
  const Sheet s = made_sheet(scene, spec);
  ASSERT_EQ(s.cells.size(), 12u);
  EXPECT_EQ(s.cells[0].frame, 2);
  EXPECT_EQ(s.cells[5].facing, 2);
  EXPECT_EQ(s.cells[5].frame, 3);
  EXPECT_EQ(sheet::frame_name("turret", 4, 7), "turret_f4_007");
  spec.first_frame = 99;
  spec.last_frame = -1;
  auto empty = sheet::SheetBuilder::make(scene, spec);
  ASSERT_TRUE(empty.ok()) << empty.error().to_string();
  EXPECT_EQ((*empty)->views(), 0);
}

TEST(Sheet, ArrayMetaListsTheSameFrames) {
  const core::Model model = load("cube.cvr");
  SheetSpec spec;
  spec.last_frame = 0;
  const Sheet s = made_sheet(render::Scene::of(model), spec);
  sheet::SheetMeta meta;
  meta.name = "cube";
  const auto hash = nlohmann::json::parse(sheet::sheet_json(s, spec, meta, "cube.png"));
  meta.format = sheet::MetaFormat::array;
  const auto array = nlohmann::json::parse(sheet::sheet_json(s, spec, meta, "cube.png"));
  ASSERT_TRUE(array["frames"].is_array());
  ASSERT_EQ(array["frames"].size(), hash["frames"].size());
  for (const auto& f : array["frames"]) {
    nlohmann::json g = f;
    g.erase("filename");
    EXPECT_EQ(g, hash["frames"][f["filename"].get<std::string>()]);
  }
  EXPECT_EQ(array["meta"]["frameTags"][1]["from"], 1);
  EXPECT_EQ(array["meta"]["frameTags"][1]["direction"], "forward");
}

// --meta aseprite: Aseprite's array export as Phaser's createFromAseprite
// reads it (tests/browser/phaser_test.mjs loads it in Phaser itself): frame i
// named "i" with a duration, the tags' from/to covering each row in order.
TEST(Sheet, AsepriteMetaNamesFramesByIndex) {
  const core::Model model = load("turret.cvr");
  SheetSpec spec;
  spec.facings = {3, 0};
  const Sheet s = made_sheet(render::Scene::of(model), spec);
  sheet::SheetMeta meta;
  meta.name = "turret";
  meta.format = sheet::MetaFormat::array;
  const auto array = nlohmann::json::parse(sheet::sheet_json(s, spec, meta, "turret.png"));
  meta.format = sheet::MetaFormat::aseprite;
  const auto ase = nlohmann::json::parse(sheet::sheet_json(s, spec, meta, "turret.png"));
  ASSERT_TRUE(ase["frames"].is_array());
  ASSERT_EQ(ase["frames"].size(), 16u);
  for (size_t i = 0; i < ase["frames"].size(); ++i) {
    nlohmann::json f = ase["frames"][i], g = array["frames"][i];
    EXPECT_EQ(f["filename"], std::to_string(i));
    EXPECT_EQ(f["duration"], sheet::kAsepriteFrameMs);
    f.erase("filename"), f.erase("duration"), g.erase("filename");
    EXPECT_EQ(f, g) << i;
  }
  const auto& tags = ase["meta"]["frameTags"];
  ASSERT_EQ(tags.size(), 2u);
  EXPECT_EQ(tags[0]["name"], "turret_f3");
  EXPECT_EQ(tags[1]["name"], "turret_f0");
  EXPECT_EQ(tags[1]["from"], 8);
  EXPECT_EQ(tags[1]["to"], 15);
  EXPECT_EQ(ase["meta"], array["meta"]);
}

// The indexed PNG loads as an atlas too: NAME_indexed.json beside it, the
// same frames, its own image, TexturePacker's pixel format INDEXED.
TEST(Sheet, IndexedPngHasItsOwnJson) {
  const core::Model model = load("cube.cvr");
  SheetSpec spec;
  spec.indexed = true;
  const Sheet s = made_sheet(render::Scene::of(model), spec);
  sheet::SheetMeta meta;
  meta.name = "cube";
  const fs::path dir = temp_dir("indexed_json");
  auto written = sheet::write_sheet_files(s, spec, meta, dir.string(), 1);
  ASSERT_TRUE(written.ok()) << written.error().to_string();
  std::vector<std::string> names;
  for (const auto& p : *written) names.push_back(fs::path(p).filename().string());
  // The group commit renames the PNGs first, then the JSONs (sheet_meta.h).
  std::vector<std::string> expected = sheet::sheet_file_names(spec, "cube");
  std::sort(names.begin(), names.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names, expected);
  EXPECT_NE(std::find(names.begin(), names.end(), "cube_indexed.json"), names.end());
  const auto main = nlohmann::json::parse(std::ifstream(dir / "cube.json"));
  const auto idx = nlohmann::json::parse(std::ifstream(dir / "cube_indexed.json"));
  EXPECT_EQ(idx["meta"]["image"], "cube_indexed.png");
  EXPECT_EQ(idx["meta"]["format"], "INDEXED");
  EXPECT_EQ(main["meta"]["format"], "INDEXED");  // the palette path's RGBA layer is a palette PNG too
  EXPECT_EQ(idx["frames"], main["frames"]);
  EXPECT_EQ(idx["meta"]["cvrsplat"]["layers"]["indexed"], "cube_indexed.png");
  auto png = io::read_indexed_png((dir / "cube_indexed.png").string());
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(idx["meta"]["size"]["w"], png->indices.width());
}

TEST(Recipe, PartSyntax) {
  auto p = sheet::parse_part("a/VB.cvr,anim=AVB.cvr,offset=1.5:-2:3,frame=4");
  ASSERT_TRUE(p.ok()) << p.error().to_string();
  EXPECT_EQ(p->file, "a/VB.cvr");
  EXPECT_EQ(p->anim, "AVB.cvr");
  EXPECT_EQ(p->offset, (core::Vec3f{1.5f, -2.f, 3.f}));
  EXPECT_EQ(p->frame, 4);
  // An argument the caller got wrong is usage, not bad bytes.
  for (const char* arg : {"x.cvr,offset=1:2", "x.cvr,frame=-1", "x.cvr,colour=3", ",frame=1"}) {
    auto bad = sheet::parse_part(arg);
    ASSERT_FALSE(bad.ok()) << arg;
    EXPECT_EQ(bad.error().kind, core::ErrorKind::usage) << bad.error().to_string();
  }
}

TEST(Recipe, FileSchema) {
  const fs::path dir = temp_dir("recipe");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  auto r = sheet::read_recipe(write("rover.json", R"({"parts": [
      {"file": "VB.cvr"}, {"file": "sub/VW01.cvr", "anim": "A.cvr", "offset": [1, 2, 3], "frame": 2}]})"));
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->name, "rover");
  ASSERT_EQ(r->parts.size(), 2u);
  EXPECT_EQ(r->parts[1].file, (dir / "sub/VW01.cvr").string());
  EXPECT_EQ(r->parts[1].anim, (dir / "A.cvr").string());
  EXPECT_EQ(r->parts[1].offset, (core::Vec3f{1, 2, 3}));
  EXPECT_EQ(r->parts[1].frame, 2);
  auto named = sheet::read_recipe(write("n.json", R"({"name": "unit7", "parts": [{"file": "a.cvr"}]})"));
  ASSERT_TRUE(named.ok());
  EXPECT_EQ(named->name, "unit7");
  for (const char* bad : {"[1]", "{}", R"({"parts": []})", R"({"parts": [{"anim": "a"}]})",
                          R"({"parts": [{"file": "a", "offset": [1, 2]}]})",
                          R"({"parts": [{"file": "a", "typo": 1}]})", R"({"name": "../x", "parts": [{"file": "a"}]})",
                          "{not json"}) {
    auto e = sheet::read_recipe(write("bad.json", bad));
    ASSERT_FALSE(e.ok()) << bad;
    EXPECT_EQ(e.error().kind, core::ErrorKind::format) << e.error().to_string();
    EXPECT_NE(e.error().to_string().find("bad.json"), std::string::npos) << e.error().to_string();
  }
  auto absent = sheet::read_recipe((dir / "absent.json").string());
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.error().kind, core::ErrorKind::not_found);
}

}  // namespace
}  // namespace cvrsplat
