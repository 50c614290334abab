// The golden-image regression suite (docs/golden.md): the sheets of
// golden/'s redistributable models equal the committed goldens exactly on
// the scalar reference and on every compiled SIMD target; the real game
// files' indexed sheets hash to golden/real_manifest.tsv; a changed pixel is
// caught and reported. CVRSPLAT_UPDATE_GOLDEN=1 rewrites goldens and manifest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/cvr_read.h"
#include "io/sha256.h"
#include "io/png_io.h"
#include "tests/png_check.h"
#include "sheet/sheet.h"
#include "tests/golden_suite.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

void report(const std::vector<std::string>& failures, const std::vector<std::string>& changes) {
  for (const std::string& c : changes) std::printf("golden: %s\n", c.c_str());
  size_t shown = 0;
  for (const std::string& f : failures)
    if (++shown <= 20) ADD_FAILURE() << f;
  if (failures.size() > shown) ADD_FAILURE() << failures.size() - shown << " more failures";
}

void check_group(const std::string& group) {
  const auto cases = test::golden_cases(group);
  ASSERT_FALSE(cases.empty()) << "no inputs in golden/" << group;
  const auto variants = test::kernel_variants();
  std::vector<std::string> failures, changes;
  for (const auto& c : cases)
    for (auto& f : test::check_golden(c, variants, changes)) failures.push_back(std::move(f));
  report(failures, changes);
  std::printf("golden/%s: %zu sheets x %zu kernels (", group.c_str(), cases.size(), variants.size());
  for (size_t i = 0; i < variants.size(); ++i)
    std::printf("%s%s", i ? ", " : "", variants[i].name.c_str());
  std::printf("), %zu failures\n", failures.size());
}

TEST(Golden, SyntheticModels) { check_group("inputs"); }
TEST(Golden, MiniMikesMetroMinis) { check_group("inputs/mmmm"); }
TEST(Golden, FlooohVoxelData) { check_group("inputs/floooh"); }
TEST(Golden, OpenHV) { check_group("openhv"); }

TEST(Golden, EveryGoldenFileHasACase) {
  for (const char* group : {"inputs", "inputs/mmmm", "inputs/floooh", "openhv"})
    for (const std::string& f : test::stale_goldens(group)) {
      if (test::update_mode()) {
        fs::remove(fs::path(test::source_dir()) / f);
        std::printf("golden: removed %s\n", f.c_str());
      } else {
        ADD_FAILURE() << f << " belongs to no case (CVRSPLAT_UPDATE_GOLDEN=1 removes it)";
      }
    }
}

// The suite can fail: one pixel changed in a copy of a golden, in the RGBA
// and then in the indexed image, is reported at that pixel with both values.
TEST(Golden, OnePixelChangedIsReported) {
  const auto cases = test::golden_cases("inputs");
  ASSERT_FALSE(cases.empty());
  const test::GoldenCase& c = cases.front();
  const fs::path src = fs::path(test::source_dir()) / c.expected;
  const fs::path tmp = fs::path(test::binary_dir()) / "golden_tmp" / "one_pixel";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  for (const char* suffix : {".png", ".json", "_indexed.png"})
    fs::copy_file(src / (c.name + suffix), tmp / (c.name + suffix));
  const std::vector<test::KernelVariant> scalar = {test::kernel_variants().front()};
  std::vector<std::string> changes;
  ASSERT_TRUE(test::check_golden(c, scalar, changes, tmp.string()).empty()) << "the copy must pass";

  // A drawn pixel in the middle of the first cell.
  auto rgba = test::read_png_rgba((tmp / (c.name + ".png")).string());
  ASSERT_TRUE(rgba.ok());
  int px = -1, py = -1;
  for (int y = rgba->height() / 16; y < rgba->height() && px < 0; ++y)
    for (int x = 0; x < rgba->width() && px < 0; ++x)
      if (rgba->at(x, y).a == 255 && y > 4) px = x, py = y;
  ASSERT_GE(px, 0);
  const render::Rgba8 was = rgba->at(px, py);
  rgba->at(px, py).r = uint8_t(was.r ^ 0x40);
  ASSERT_TRUE(io::write_rgba_png((tmp / (c.name + ".png")).string(), *rgba));
  auto failures = test::check_golden(c, scalar, changes, tmp.string());
  ASSERT_EQ(failures.size(), 1u);
  const std::string at = "first at (" + std::to_string(px) + ", " + std::to_string(py) + ")";
  const std::string want = "expected (" + std::to_string(was.r ^ 0x40) + ", " + std::to_string(was.g);
  const std::string got = "actual (" + std::to_string(was.r) + ", " + std::to_string(was.g);
  EXPECT_NE(failures[0].find("1 of "), std::string::npos) << failures[0];
  EXPECT_NE(failures[0].find(at), std::string::npos) << failures[0];
  EXPECT_NE(failures[0].find(want), std::string::npos) << failures[0];
  EXPECT_NE(failures[0].find(got), std::string::npos) << failures[0];
  const fs::path out = fs::path(test::binary_dir()) / "golden_out" / "scalar" / c.expected;
  EXPECT_NE(failures[0].find((out / (c.name + ".diff.png")).string()), std::string::npos) << failures[0];
  EXPECT_NE(failures[0].find("actual " + (out / (c.name + ".png")).string()), std::string::npos)
      << failures[0];
  EXPECT_TRUE(fs::exists(out / (c.name + ".diff.png")));
  EXPECT_TRUE(fs::exists(out / (c.name + ".png")));
  std::printf("reported: %s\n", failures[0].c_str());

  // Restore the RGBA, change one index.
  fs::copy_file(src / (c.name + ".png"), tmp / (c.name + ".png"), fs::copy_options::overwrite_existing);
  auto indexed = test::read_png_indexed((tmp / (c.name + "_indexed.png")).string());
  ASSERT_TRUE(indexed.ok());
  const uint8_t old_index = indexed->indices.at(px, py);
  indexed->indices.at(px, py) = uint8_t(old_index + 1);
  render::ImageU8 drawn(indexed->indices.width(), indexed->indices.height());
  for (int y = 0; y < drawn.height(); ++y)
    for (int x = 0; x < drawn.width(); ++x) drawn.at(x, y) = indexed->alpha[indexed->indices.at(x, y)] != 0;
  drawn.at(px, py) = 1;
  ASSERT_TRUE(io::write_indexed_png((tmp / (c.name + "_indexed.png")).string(), indexed->indices,
                                        &drawn, indexed->palette));
  failures = test::check_golden(c, scalar, changes, tmp.string());
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].find("_indexed.png: 1 of "), std::string::npos) << failures[0];
  EXPECT_NE(failures[0].find(at + " (facing 0, frame 0): expected index " + std::to_string(old_index + 1) +
                             ", actual index " + std::to_string(old_index)),
            std::string::npos)
      << failures[0];
  EXPECT_TRUE(changes.empty()) << "a check against another folder never updates";
}

// ---- The real game files: hashes only (golden/real_manifest.tsv).

bool has_geometry(const core::Model& m) {
  for (const auto& o : m.objects)
    for (const auto& lod : o.lods)
      if (!lod.voxels.x.empty()) return true;
  return false;
}

std::string index_sha(const render::ImageU8& img) {  // row-major, width × height bytes
  std::string bytes;
  bytes.reserve(size_t(img.width()) * size_t(img.height()));
  for (int y = 0; y < img.height(); ++y)
    bytes.append(reinterpret_cast<const char*>(img.row(y)), size_t(img.width()));
  return io::sha256_hex(bytes);
}

// "file<TAB>frame" -> "width<TAB>height<TAB>sha256" of the indexed sheet, all
// 8 facings, zoom 0, the file's own colour path.
using Manifest = std::map<std::string, std::string>;

Manifest real_manifest(const std::vector<test::KernelVariant>& variants, std::vector<std::string>& failures) {
  Manifest out;
  for (const std::string& path : test::smac_cvr_files()) {
    auto m = core::load_cvr(path);
    if (!m.ok()) {
      failures.push_back(m.error().to_string());
      continue;
    }
    if (!has_geometry(*m)) continue;  // animation-only files draw nothing
    const render::Scene scene = render::Scene::of(*m);
    const int last = std::max(1, int(m->frames)) - 1;
    for (int frame : last ? std::vector<int>{0, last} : std::vector<int>{0}) {
      sheet::SheetSpec spec;
      spec.view.colour = m->material ? render::ColourPath::material : render::ColourPath::palette;
      spec.indexed = true;
      spec.first_frame = spec.last_frame = frame;
      const std::string key = fs::path(path).filename().string() + "\t" + std::to_string(frame);
      for (const auto& v : variants) {
        const sheet::Sheet s = test::make_sheet_with(scene, spec, v);
        const std::string row =
            std::to_string(s.width) + "\t" + std::to_string(s.height) + "\t" + index_sha(s.index);
        if (!out.count(key)) out[key] = row;
        else if (out[key] != row)
          failures.push_back(key + ": " + v.name + " gives " + row + ", scalar " + out[key]);
      }
    }
  }
  return out;
}

const char* const kManifestHeader =
    "# sha256 of the indexed sheet buffer (row-major, width x height bytes) of each real file of\n"
    "# ../shared/testdata/smac with geometry: zoom 0, 8 facings, one frame (0 and the last), the\n"
    "# file's colour path. Hashes only: no image of a game file is ever committed. Written by\n"
    "# CVRSPLAT_UPDATE_GOLDEN=1 test_golden (docs/golden.md).\n"
    "# file\tframe\twidth\theight\tsha256\n";

Manifest read_manifest(const fs::path& p) {
  Manifest m;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t a = line.find('\t'), b = line.find('\t', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    m[line.substr(0, b)] = line.substr(b + 1);
  }
  return m;
}

TEST(Golden, RealFilesMatchManifest) {
  if (test::smac_dir().empty())
    GTEST_SKIP() << "real data absent (../shared/testdata/smac): manifest not checked";
  const fs::path path = fs::path(test::source_dir()) / "golden" / "real_manifest.tsv";
  std::vector<std::string> failures, changes;
  const Manifest got = real_manifest(test::kernel_variants(), failures);
  ASSERT_FALSE(got.empty());
  const Manifest want = read_manifest(path);
  for (const auto& [key, row] : got) {
    auto it = want.find(key);
    if (it == want.end()) changes.push_back("new " + key + "\t" + row);
    else if (it->second != row) changes.push_back("changed " + key + ": " + it->second + " -> " + row);
  }
  for (const auto& [key, row] : want)
    if (!got.count(key)) changes.push_back("gone " + key + "\t" + row);
  if (test::update_mode()) {
    if (!changes.empty()) {
      std::ofstream f(path, std::ios::binary);
      f << kManifestHeader;
      for (const auto& [key, row] : got) f << key << "\t" << row << "\n";
    }
    report(failures, changes);
  } else {
    for (const std::string& c : changes) failures.push_back("real_manifest.tsv: " + c);
    report(failures, {});
  }
  std::printf("real files: %zu sheets, %zu differences from the manifest\n", got.size(), changes.size());
}

}  // namespace
}  // namespace cvrsplat
