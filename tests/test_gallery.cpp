// The gallery page (sheet/gallery.h): which files it takes, how it groups a
// sheet's layers and unit.json, that it embeds the JSON as written and that
// no string in it can end its <script>. The page in a browser:
// tests/browser/gallery_test.mjs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/cvr_read.h"
#include "sheet/sheet.h"
#include "sheet/sheet_meta.h"
#include "sheet/gallery.h"
#include "testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(test::binary_dir()) / "test_gallery_tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_sheet(const fs::path& dir, const std::string& name, bool layers) {
  auto model = core::load_cvr(test::source_dir() + "/golden/inputs/cube.cvr");
  ASSERT_TRUE(model.ok());
  sheet::SheetSpec spec;
  spec.last_frame = 0;
  spec.composite = layers, spec.indexed = layers;
  const sheet::Sheet s = test::made_sheet(render::Scene::of(*model), spec, name);
  ASSERT_FALSE(::testing::Test::HasFailure());
  sheet::SheetMeta meta;
  meta.name = name;
  ASSERT_TRUE(sheet::write_sheet_files(s, spec, meta, dir.string(), 1).ok());
}

// The data the page embeds, keys in their order.
nlohmann::ordered_json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"cvrsplat-data\">";
  const size_t at = html.find(open);
  EXPECT_NE(at, std::string::npos);
  const size_t from = at + open.size(), to = html.find("</script>", from);
  return nlohmann::ordered_json::parse(html.substr(from, to - from));
}

TEST(Gallery, EmbedsEverySheetWithItsLayersAndUnit) {
  const fs::path dir = temp_dir("sheets");
  write_sheet(dir, "b_cube", true);
  write_sheet(dir, "a_cube", false);
  std::ofstream(dir / "b_cube.unit.json") << R"({"name": "b_cube", "chassis": "Speeder", "parts": []})";
  std::ofstream(dir / "index.json") << R"({"units": []})";   // units' index: not a sheet, not reported
  std::ofstream(dir / "other.json") << R"({"frames": {}, "meta": {"app": "TexturePacker"}})";
  std::ofstream(dir / "broken.json") << R"({"frames": )";
  auto g = sheet::write_gallery(dir.string());
  ASSERT_TRUE(g.ok()) << g.error().to_string();
  EXPECT_EQ(g->sheets, 2);
  EXPECT_EQ(g->skipped, (std::vector<std::string>{"broken.json: not a cvrsplat sheet",
                                                  "other.json: not a cvrsplat sheet"}));
  std::ifstream in(dir / "index.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(html, g->html);
  const nlohmann::ordered_json data = page_data(html);
  ASSERT_EQ(data["sheets"].size(), 2u);
  const auto& a = data["sheets"][0];
  const auto& b = data["sheets"][1];
  EXPECT_EQ(a["name"], "a_cube");
  EXPECT_EQ(a["images"].dump(), R"({"unit":"a_cube.png"})");
  EXPECT_FALSE(a.contains("unit"));
  EXPECT_EQ(b["json"], "b_cube.json");
  EXPECT_EQ(nlohmann::json(b["images"]),
            (nlohmann::json{{"unit", "b_cube.png"}, {"shadow", "b_cube_shadow.png"},
                            {"composite", "b_cube_composite.png"}, {"indexed", "b_cube_indexed.png"}}));
  EXPECT_EQ(b["unit"]["chassis"], "Speeder");
  // The sheet's JSON as written, keys in their order (the page reads a hash's frames in order).
  std::ifstream sheet(dir / "b_cube.json");
  EXPECT_EQ(b["sheet"].dump(), nlohmann::ordered_json::parse(sheet).dump());
}

// -r: the sheets of the folders below, named and linked by their paths from the
// top; the same name in two folders stays two sheets; a symbolic link to a
// folder above is not followed (no cycle), and without -r only the top is read.
TEST(Gallery, RecursiveTakesTheFoldersBelowByTheirPaths) {
  const fs::path dir = temp_dir("tree");
  write_sheet(dir, "top", false);
  fs::create_directories(dir / "speeder" / "laser");
  write_sheet(dir / "speeder", "cube", true);
  write_sheet(dir / "speeder" / "laser", "cube", false);
  std::ofstream(dir / "speeder" / "cube.unit.json") << R"({"name": "cube", "chassis": "Speeder", "parts": []})";
  fs::create_directory_symlink("..", dir / "speeder" / "laser" / "up");
  auto flat = sheet::gallery_page(dir.string());
  ASSERT_TRUE(flat.ok()) << flat.error().to_string();
  EXPECT_EQ(flat->sheets, 1);
  auto g = sheet::gallery_page(dir.string(), true);
  ASSERT_TRUE(g.ok()) << g.error().to_string();
  EXPECT_EQ(g->sheets, 3);
  EXPECT_TRUE(g->skipped.empty());
  const nlohmann::ordered_json data = page_data(g->html);
  ASSERT_EQ(data["sheets"].size(), 3u);
  const auto& mid = data["sheets"][0];  // in name order
  const auto& inner = data["sheets"][1];
  EXPECT_EQ(inner["name"], "speeder/laser/cube");
  EXPECT_EQ(inner["json"], "speeder/laser/cube.json");
  EXPECT_EQ(inner["images"].dump(), R"({"unit":"speeder/laser/cube.png"})");
  EXPECT_FALSE(inner.contains("unit"));
  EXPECT_EQ(mid["name"], "speeder/cube");
  EXPECT_EQ(mid["images"]["shadow"], "speeder/cube_shadow.png");
  EXPECT_EQ(mid["unit"]["chassis"], "Speeder");
  EXPECT_EQ(data["sheets"][2]["name"], "top");
  for (const auto& s : data["sheets"])
    for (const auto& [layer, png] : s["images"].items())
      EXPECT_TRUE(fs::is_regular_file(dir / png.get<std::string>())) << png;
}

// A '<' in any string becomes \u003c: no name ("<!--<script>" here; "</script>" cannot be
// a file name) changes how HTML reads the data element.
TEST(Gallery, NoStringEndsTheScript) {
  const fs::path dir = temp_dir("script");
  write_sheet(dir, "x<!--<script>", false);
  auto g = sheet::gallery_page(dir.string());
  ASSERT_TRUE(g.ok()) << g.error().to_string();
  ASSERT_EQ(g->sheets, 1);
  const std::string& html = g->html;
  const size_t data = html.find("id=\"cvrsplat-data\">");
  const size_t end = html.find("</script>", data);
  EXPECT_EQ(html.find("<", data + 19), end) << "a '<' inside the embedded JSON";
  EXPECT_EQ(page_data(html)["sheets"][0]["name"], "x<!--<script>");
}

TEST(Gallery, ErrorsNameTheFolder) {
  auto g = sheet::gallery_page((fs::path(test::binary_dir()) / "no such folder").string());
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().kind, core::ErrorKind::not_found);
  EXPECT_NE(g.error().to_string().find("no such folder"), std::string::npos);
  const fs::path dir = temp_dir("empty");
  auto empty = sheet::gallery_page(dir.string());
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->sheets, 0);
  EXPECT_EQ(page_data(empty->html)["sheets"].size(), 0u);
}

}  // namespace
}  // namespace cvrsplat
