#include "tests/golden_suite.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <hwy/targets.h>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/cvr_read.h"
#include "io/sha256.h"
#include "io/image_diff.h"
#include "io/png_io.h"
#include "sheet/sheet.h"
#include "sheet/sheet_meta.h"
#include "tests/png_check.h"
#include "tests/testutil.h"

namespace cvrsplat::test {
namespace {

namespace fs = std::filesystem;
using render::ImageRgba8;
using render::Rgba8;

// The larger zoom: twice the game's scale, where the engine picks other
// LODs (engine-render §1) and every voxel covers more pixels.
constexpr int kLargeZoom = 16;

std::string expected_folder(const std::string& group) {
  if (group == "inputs") return "golden/expected";
  if (group.rfind("inputs/", 0) == 0) return "golden/expected/" + group.substr(7);
  return "golden/" + group + "/expected";
}

const char* path_name(render::ColourPath p) {
  return p == render::ColourPath::material ? "material" : "palette";
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The JSON without the tool's version, which changes with every release,
// and without the PNG hashes (meta.cvrsplat.layers_sha256), which hash the
// compressed bytes (checked against the files in load_golden): neither is
// part of what a sheet looks like. Re-dumped as the writer dumps it.
std::string comparable_json(const std::string& text) {
  auto doc = nlohmann::ordered_json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("meta") ||
      !doc["meta"].contains("cvrsplat"))
    return text;
  auto& block = doc["meta"]["cvrsplat"];
  if (block.contains("tool_version")) block["tool_version"] = "*";
  block.erase("layers_sha256");
  return doc.dump(1, '\t') + "\n";
}

// Line number (1-based) and both lines of the first difference; 0 when equal.
std::string first_line_difference(const std::string& want, const std::string& got) {
  std::istringstream a(want), b(got);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = bool(std::getline(a, la)), hb = bool(std::getline(b, lb));
    if (!ha && !hb) return {};
    if (!ha || !hb || la != lb)
      return "line " + std::to_string(line) + ": expected '" + (ha ? la : "<end>") + "', actual '" +
             (hb ? lb : "<end>") + "'";
  }
}

// Palette indices as an image compare_images can read: the index in the
// colour channels, drawn pixels opaque, the background transparent (whatever
// its index), so an index that changes is a difference even when two
// palette entries share a colour.
render::ImageRgba8 index_image(const render::ImageU8& index, const render::ImageU8& coverage) {
  render::ImageRgba8 out(index.width(), index.height());
  for (int y = 0; y < index.height(); ++y)
    for (int x = 0; x < index.width(); ++x) {
      const uint8_t i = index.at(x, y);
      out.at(x, y) = coverage.at(x, y) ? render::Rgba8{i, i, i, 255} : render::Rgba8{};
    }
  return out;
}

render::ImageRgba8 index_image(const io::IndexedImage& png) {
  render::ImageU8 drawn(png.indices.width(), png.indices.height());
  for (int y = 0; y < drawn.height(); ++y)
    for (int x = 0; x < drawn.width(); ++x) drawn.at(x, y) = png.alpha[png.indices.at(x, y)] != 0;
  return index_image(png.indices, drawn);
}

struct Golden {
  std::string error;  // why the files could not be read (missing: not yet generated)
  render::ImageRgba8 rgba, index;
  io::Palette palette{};
  std::string json;
};

struct Rendered {
  sheet::Sheet sheet;
  sheet::SheetSpec spec;
  sheet::SheetMeta meta;
  std::string json;
  render::ImageRgba8 index;
};

Golden load_golden(const fs::path& dir, const std::string& name) {
  Golden g;
  const fs::path png = dir / (name + ".png"), ipng = dir / (name + "_indexed.png"),
                 json = dir / (name + ".json");
  for (const fs::path& p : {png, ipng, json})
    if (!fs::exists(p)) {
      g.error = p.string() + " is missing (run the test with CVRSPLAT_UPDATE_GOLDEN=1)";
      return g;
    }
  auto rgba = test::read_png_rgba(png.string());
  auto indexed = test::read_png_indexed(ipng.string());
  if (!rgba.ok() || !indexed.ok()) {
    g.error = !rgba.ok() ? rgba.error().to_string() : indexed.error().to_string();
    return g;
  }
  g.rgba = std::move(*rgba);
  g.index = index_image(*indexed);
  g.palette = indexed->palette;
  const std::string text = read_text(json);
  // Goldens written since the JSON names its PNGs' SHA-256 must match them
  // (docs/sheets.md); older ones name none and are compared as they are.
  if (text.find("\"layers_sha256\"") != std::string::npos)
    if (auto st = sheet::verify_sheet_json(json.string()); !st) {
      g.error = st.error().to_string();
      return g;
    }
  g.json = comparable_json(text);
  return g;
}

Rendered render_case(const GoldenCase& c, const core::Model& model, const std::string& sha,
                     const KernelVariant& v) {
  Rendered r;
  r.spec.view.zoom = c.zoom;
  r.spec.view.colour = c.colour;
  r.spec.indexed = true;
  r.meta.name = c.name;
  r.meta.sources = {sheet::SheetSource{"model", c.input, sha}};
  r.sheet = make_sheet_with(render::Scene::of(model), r.spec, v);
  // meta.format is the unit PNG's (INDEXED on the palette path): its colour
  // type, which no level changes, from the cheapest encoding.
  auto unit_png = sheet::encode_layer(r.sheet, r.spec, sheet::SheetLayer::unit, 0);
  if (!unit_png) throw std::runtime_error(unit_png.error().to_string());
  r.json = comparable_json(
      sheet::sheet_json(r.sheet, r.spec, r.meta, c.name + ".png", sheet::layer_pixel_format(*unit_png)));
  r.index = index_image(r.sheet.index, r.sheet.coverage);
  return r;
}

std::string rgba_text(const render::Rgba8& p) {
  std::ostringstream s;
  s << "(" << int(p.r) << ", " << int(p.g) << ", " << int(p.b) << ", " << int(p.a) << ")";
  return s.str();
}

std::string index_text(const render::Rgba8& p) { return p.a ? "index " + std::to_string(p.r) : "background"; }

// Which frame of SHEET holds sheet pixel (x, y), for the message.
std::string cell_at(const sheet::Sheet& sheet, int x, int y) {
  for (const sheet::SheetCell& c : sheet.cells)
    if (x >= c.x && y >= c.y && x < c.x + c.w && y < c.y + c.h)
      return " (facing " + std::to_string(c.facing) + ", frame " + std::to_string(c.frame) + ")";
  return " (padding)";
}

// One image's verdict; empty when exact. FILE is the golden's name: the
// actual image is written as OUT/FILE (by differences()), the diff beside it.
std::string image_difference(const std::string& label, const std::string& file, const render::ImageRgba8& want,
                             const render::ImageRgba8& got, bool indices, const sheet::Sheet& sheet,
                             const fs::path& out) {
  const io::DiffStats s = io::compare_images(want, got);
  if (s.same_size() && s.differing == 0) return {};
  std::ostringstream m;
  m << label << " " << file << ": ";
  if (!s.same_size()) {
    m << "size differs: expected " << s.width_a << "x" << s.height_a << ", actual " << s.width_b << "x"
      << s.height_b << "\n  actual " << (out / file).string();
    return m.str();
  }
  auto value = indices ? index_text : rgba_text;
  m << s.differing << " of " << s.pixels << " pixels differ (" << s.percent(s.differing) << "%); first at ("
    << s.first.x << ", " << s.first.y << ")" << cell_at(sheet, s.first.x, s.first.y) << ": expected "
    << value(s.first.a) << ", actual " << value(s.first.b) << "; largest channel difference "
    << s.max_error << " at (" << s.max_at.x << ", " << s.max_at.y << ")\n  actual " << (out / file).string();
  const fs::path diff = out / (fs::path(file).stem().string() + ".diff.png");
  if (io::write_rgba_png(diff.string(), io::make_diff_image(want, got), 1))
    m << "\n  diff   " << diff.string();
  return m.str();
}

// Every way RENDERED differs from GOLDEN; the actual files are written to OUT when any.
std::vector<std::string> differences(const GoldenCase& c, const Golden& g, const Rendered& r,
                                     const std::string& label, const fs::path& out) {
  std::vector<std::string> found;
  if (!g.error.empty()) return {label + ": " + g.error};
  fs::create_directories(out);
  if (auto d = image_difference(label, c.name + ".png", g.rgba, r.sheet.rgba, false, r.sheet, out);
      !d.empty())
    found.push_back(d);
  if (auto d = image_difference(label, c.name + "_indexed.png", g.index, r.index, true, r.sheet, out);
      !d.empty())
    found.push_back(d);
  for (int k = 0; k < 256; ++k)
    if (g.palette[size_t(k)] != r.sheet.palette[size_t(k)]) {
      found.push_back(label + " " + c.name + "_indexed.png: palette entry " + std::to_string(k) + " differs");
      break;
    }
  if (auto d = first_line_difference(g.json, r.json); !d.empty())
    found.push_back(label + " " + c.name + ".json: " + d + "\n  actual " +
                    (out / (c.name + ".json")).string());
  if (found.empty()) return found;
  if (auto written = sheet::write_sheet_files(r.sheet, r.spec, r.meta, out.string(), 1); !written.ok())
    found.push_back(written.error().to_string());
  return found;
}

}  // namespace

std::vector<GoldenCase> golden_cases(const std::string& group) {
  std::vector<std::string> stems;
  const fs::path dir = fs::path(source_dir()) / "golden" / group;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".cvr") stems.push_back(e.path().stem().string());
  std::sort(stems.begin(), stems.end());
  std::vector<GoldenCase> out;
  for (const std::string& stem : stems)
    for (int zoom : {0, kLargeZoom}) {
      for (auto colour : {render::ColourPath::palette, render::ColourPath::material}) {
        GoldenCase c;
        c.input = "golden/" + group + "/" + stem + ".cvr";
        c.expected = expected_folder(group);
        c.name = stem + "_z" + std::to_string(zoom) + "_" + path_name(colour);
        c.zoom = zoom;
        c.colour = colour;
        out.push_back(c);
      }
    }
  return out;
}

std::vector<KernelVariant> kernel_variants() {
  std::vector<KernelVariant> out = {{"scalar", render::Kernel::scalar, 0}};
#if !CVRSPLAT_FORCE_SCALAR
  for (int64_t t : hwy::SupportedAndGeneratedTargets())
    out.push_back({hwy::TargetName(t), render::Kernel::best, t});
#endif
  return out;
}

sheet::Sheet make_sheet_with(const render::Scene& scene, sheet::SheetSpec spec,
                              const KernelVariant& variant) {
  spec.kernel = variant.kernel;
  if (variant.target) hwy::SetSupportedTargetsForTest(variant.target);
  auto s = sheet::make_sheet(scene, spec);
  if (variant.target) hwy::SetSupportedTargetsForTest(0);
  // The golden inputs are within every sheet limit: an error here is a bug.
  if (!s) throw std::runtime_error(s.error().to_string());
  return std::move(s).value();
}

bool update_mode() {
  const char* v = std::getenv("CVRSPLAT_UPDATE_GOLDEN");
  return v && std::string(v) == "1";
}

std::vector<std::string> check_golden(const GoldenCase& c, const std::vector<KernelVariant>& variants,
                                      std::vector<std::string>& changes, const std::string& expected_dir) {
  const fs::path src = fs::path(source_dir()) / c.input;
  auto model = core::load_cvr(src.string());
  if (!model.ok()) return {c.input + ": " + model.error().to_string()};
  auto sha = io::sha256_file(src.string());
  if (!sha.ok()) return {sha.error().to_string()};
  const fs::path dir = expected_dir.empty() ? fs::path(source_dir()) / c.expected : fs::path(expected_dir);
  const fs::path out_root = fs::path(binary_dir()) / "golden_out";
  Golden golden = load_golden(dir, c.name);

  if (update_mode() && expected_dir.empty()) {
    // The scalar kernel is the reference the goldens are made with.
    const Rendered ref = render_case(c, *model, *sha, {"scalar", render::Kernel::scalar, 0});
    const auto diff = differences(c, golden, ref, "scalar", out_root / "update" / c.expected);
    if (!diff.empty()) {
      fs::create_directories(dir);
      auto st = sheet::write_sheet_files(ref.sheet, ref.spec, ref.meta, dir.string(), 9);
      if (!st.ok()) return {st.error().to_string()};
      const bool fresh = !golden.error.empty() && golden.error.find("is missing") != std::string::npos;
      changes.push_back((fresh ? "new " : "changed ") + c.expected + "/" + c.name +
                        (fresh ? std::string() : ":\n    " + diff.front()));
      golden = load_golden(dir, c.name);
    }
  }

  std::vector<std::string> failures;
  for (const KernelVariant& v : variants) {
    const Rendered r = render_case(c, *model, *sha, v);
    for (auto& d : differences(c, golden, r, v.name, out_root / v.name / c.expected))
      failures.push_back(std::move(d));
  }
  return failures;
}

std::vector<std::string> stale_goldens(const std::string& group) {
  std::set<std::string> made;
  for (const GoldenCase& c : golden_cases(group))
    // _indexed.json: write_sheet_files writes it when a golden is remade; it is not kept.
    for (const char* suffix : {".png", ".json", "_indexed.png", "_indexed.json"}) made.insert(c.name + suffix);
  std::vector<std::string> stale;
  const std::string folder = expected_folder(group);
  const fs::path dir = fs::path(source_dir()) / folder;
  if (!fs::is_directory(dir)) return stale;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || ext == ".md" || ext == ".txt") continue;
    if (!made.count(e.path().filename().string()))
      stale.push_back(folder + "/" + e.path().filename().string());
  }
  std::sort(stale.begin(), stale.end());
  return stale;
}

}  // namespace cvrsplat::test
