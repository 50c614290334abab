// The game's own renders (engine-refs): every image must match the render's
// palette indices exactly, except the float ties the folder's README lists,
// which are held to its counts. Two sets: shipped-light/ with the default
// options (the shipped game's light), and the top level with --light builtin.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/cvr_read.h"
#include "io/sha256.h"
#include "io/png_io.h"
#include "render/render.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

// engine-refs/README.md "Known float ties": the most pixels each may differ.
const std::map<std::string, int> kBuiltinTies = {
    {"VSPTf_z0_f0.png", 21},  {"VSPTf_z16_f0.png", 79}, {"VCUA00_z16_f7.png", 2},
    {"VCUA01_z0_f6.png", 3},  {"VCUA01_z16_f6.png", 8}, {"VI_z16_f1.png", 1},
    {"VT_z16_f3.png", 4},     {"Vwntu_z0_f6.png", 2},
};

std::string index_sha(const render::ImageU8& img) {
  std::vector<uint8_t> raw;
  raw.reserve(size_t(img.width()) * img.height());
  for (int y = 0; y < img.height(); ++y) raw.insert(raw.end(), img.row(y), img.row(y) + img.width());
  return io::sha256_hex(raw);
}

// README "shipped-light/": only VT_z16_f3's stale-depth tie remains.
const std::map<std::string, int> kShippedTies = {{"VT_z16_f3.png", 4}};

// Every image of REFS/manifest.json against the render with LIGHT (nullopt:
// the default ViewSpec).
void check_set(const std::string& refs, std::optional<core::Vec3f> light, const std::map<std::string, int>& kTies) {
  const std::string smac = test::smac_dir();
  std::ifstream in(refs + "/manifest.json");
  ASSERT_TRUE(in) << "no manifest.json in " << refs;
  const nlohmann::json manifest = nlohmann::json::parse(in);

  std::map<std::string, std::unique_ptr<core::Model>> models;
  render::PreparedView scratch;
  render::Frame frame;
  int images = 0, exact = 0, tie_images = 0;
  for (const auto& [name, e] : manifest.items()) {
    const std::string file = e["file"];
    auto& m = models[file];
    if (!m) {
      auto r = core::load_cvr(test::find_ci(smac, file));
      ASSERT_TRUE(r.ok()) << file << ": " << r.error().to_string();
      m = std::make_unique<core::Model>(std::move(r.value()));
    }
    render::ViewSpec spec;
    if (light) spec.light = *light;
    spec.zoom = e["zoom"];
    spec.facing = e["facing"];
    spec.frame = e["frame"];
    const render::Scene scene = render::Scene::of(*m);
    // The reference kernel is what is compared with the game; the fast path
    // must agree with it bit for bit (test_render_simd.cpp covers all targets).
    const render::Canvas canvas = render::resolve_canvas(scene, spec, scratch);
    render::prepare_view(scene, spec, canvas, scratch);
    render::draw_prepared(scratch, scene.rgb(), frame, render::kOutIndex, render::Kernel::scalar);
    ASSERT_EQ(frame.canvas.width, int(e["size"][0])) << name;
    ASSERT_EQ(frame.canvas.height, int(e["size"][1])) << name;
    ASSERT_EQ(frame.canvas.ax, int(e["anchor"][0])) << name;
    ASSERT_EQ(frame.canvas.ay, int(e["anchor"][1])) << name;
    ++images;
    if (index_sha(frame.index) == e["sha256_indices"]) {
      ++exact;
      if (kTies.count(name)) std::printf("engine-ref %s: 0 differing pixels (listed tie)\n", name.c_str());
      continue;
    }
    auto ref = io::read_indexed_png(refs + "/" + name);
    ASSERT_TRUE(ref.ok()) << ref.error().to_string();
    int diff = 0;
    for (int y = 0; y < frame.canvas.height; ++y)
      for (int x = 0; x < frame.canvas.width; ++x)
        diff += ref->indices.at(x, y) != frame.index.at(x, y);
    const auto tie = kTies.find(name);
    std::printf("engine-ref %s: %d differing pixels%s\n", name.c_str(), diff,
                tie != kTies.end() ? " (listed tie)" : "");
    if (tie != kTies.end()) {
      ++tie_images;
      EXPECT_LE(diff, tie->second) << name;
    } else {
      ADD_FAILURE() << name << ": " << diff << " differing pixels";
    }
  }
  std::printf("engine-refs %s: %d images, %d identical, %d listed ties within their counts\n", refs.c_str(),
              images, exact, tie_images);
  EXPECT_EQ(images, 1472);
}

TEST(EngineRefs, ShippedLightImagesMatchTheDefaultRender) {
  const std::string refs = test::refs_dir(), smac = test::smac_dir();
  if (refs.empty() || smac.empty()) GTEST_SKIP() << "engine-refs or smac folder absent";
  if (!std::ifstream(refs + "/shipped-light/manifest.json")) GTEST_SKIP() << "no engine-refs/shipped-light";
  check_set(refs + "/shipped-light", std::nullopt, kShippedTies);
}

TEST(EngineRefs, BuiltinLightImagesMatchTheBuiltinRender) {
  const std::string refs = test::refs_dir(), smac = test::smac_dir();
  if (refs.empty() || smac.empty()) GTEST_SKIP() << "engine-refs or smac folder absent";
  check_set(refs, render::kBuiltinLight, kBuiltinTies);
}

}  // namespace
}  // namespace cvrsplat
