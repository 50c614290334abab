// The 58 units of engine-refs/units, built by the catalogue and drawn by the
// renderer, against the game's own images (faction slot 1, zoom 0, counter 0,
// 100x75, origin (50, 50)): the palette index of every pixel. The target is
// 0 differing pixels; every differing image is reported and an image with
// more than 8 fails. Skips without ../shared/testdata.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/png_io.h"
#include "render/render.h"
#include "units/unit_scene.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

TEST(UnitRefs, RendersMatchTheGamesUnitImages) {
  const std::string smac = test::smac_dir(), refs = test::refs_dir();
  if (smac.empty() || refs.empty()) GTEST_SKIP() << "no ../shared/testdata/smac or engine-refs";
  auto data = units::load_unit_data(smac);
  ASSERT_TRUE(data) << data.error().to_string();
  std::ifstream f(refs + "/units/manifest.json");
  ASSERT_TRUE(f) << "units/manifest.json";
  const auto manifest = nlohmann::json::parse(f);
  units::ModelCache cache;
  render::PreparedView scratch;
  render::Frame frame;
  int images = 0, exact = 0;
  long long differing = 0;
  for (const auto& [name, m] : manifest.items()) {
    const auto ids = m["ids"].get<std::vector<int>>();
    units::UnitSpec s;
    s.chassis = ids[0], s.weapon = ids[1], s.armour = ids[2], s.reactor = ids[3];
    s.faction = m["faction_slot"].get<int>();
    s.counter = m["frame_counter"].get<int>();
    auto unit = units::build_unit(data->components, s, data->offsets);
    ASSERT_TRUE(unit) << name << ": " << unit.error().to_string();
    auto us = units::unit_scene(data.value(), unit.value(), cache);
    ASSERT_TRUE(us) << us.error().to_string();
    for (int facing = 0; facing < 8; ++facing) {
      const std::string file = name + "_f" + std::to_string(facing) + ".png";
      auto ref = io::read_indexed_png(refs + "/units/" + file);
      ASSERT_TRUE(ref) << ref.error().to_string();
      render::ViewSpec spec = unit->view(m["zoom"].get<int>());
      spec.facing = facing;
      render::render_view(us->scene, spec, scratch, frame, render::kOutIndex);
      const auto& want = ref->indices;
      ASSERT_EQ(frame.index.width(), want.width()) << file;
      ASSERT_EQ(frame.index.height(), want.height()) << file;
      int diff = 0;
      for (int y = 0; y < want.height(); ++y)
        for (int x = 0; x < want.width(); ++x)
          diff += (frame.coverage.at(x, y) ? frame.index.at(x, y) : 0) != want.at(x, y);
      ++images;
      exact += diff == 0;
      differing += diff;
      if (diff) std::printf("differs: %s: %d px\n", file.c_str(), diff);
      EXPECT_LE(diff, 8) << file;
    }
  }
  std::printf("unit refs: %d of %d images identical, %lld differing pixels in all\n", exact, images, differing);
  EXPECT_EQ(images, 58 * 8);
}

}  // namespace
}  // namespace cvrsplat
