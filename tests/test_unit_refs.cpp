// Units built by the catalogue and drawn by the renderer, against the game's
// own images (faction slot 1, zoom 0, counter 0, 100x75, origin (50, 50)):
// the palette index of every pixel.
// - shipped-light/units-matrix (246 units): the default options, the light
//   the folder's system.txt gives (the shipped one). The Probability Sheath
//   units there are the game's first pass only, so they are compared
//   without our overlay pass.
// - shipped-light/units and units (58 units each): the default light and
//   --light builtin.
// Every image must be identical except the listed ties, held to their counts.
// Skips without ../shared/testdata.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/png_io.h"
#include "render/render.h"
#include "units/unit_scene.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

// Terraforming Unit, facing 6: the game leaves (98, 27..29) empty in the
// Gravship unit (and in the Synthmetal Copter of units/). The same voxels of
// vwntu land on the same three pixels at the same depths in that view of the
// Speeder and Copter Terraforming units, and there the game draws them
// (TerraformerTieIsADrawTheGameMakesElsewhere checks this). The emptiness is
// therefore not a rule of the unit's own draw but state between renders:
// small offsets of the view (up to 0.01 scene units) do not move these
// voxels, so it is no rounding tie. engine-details §7 "Stale depths between
// renders" names the mechanism (the cleared rectangle's last two depths of a
// row, here x = 98 and 99 at the cell's edge); we draw the clean-buffer image.
using Ties = std::map<std::string, int>;
const Ties kMatrixTies = {{"Gravship-Terraforming_Unit-No_Armor-Fission_Reactor-slot1_f6.png", 3}};
const Ties kUnitTies = {{"Gravship-Terraforming_Unit-No_Armor-Fission_Reactor-slot1_f6.png", 3},
                        {"Copter-Terraforming_Unit-Synthmetal_Armor-Fission_Reactor-slot1_f6.png", 3}};

struct RefStats {
  int units = 0, images = 0, exact = 0;
  long long differing = 0;
};

// Every unit of DIR/manifest.json drawn with LIGHT (nullopt: the default
// ViewSpec), first pass only; 0 differing pixels but for TIES.
RefStats check_units(const units::UnitData& data, const std::string& dir, std::optional<core::Vec3f> light,
                     const Ties& ties) {
  RefStats st;
  std::ifstream f(dir + "/manifest.json");
  EXPECT_TRUE(f) << dir << "/manifest.json";
  if (!f) return st;
  const auto manifest = nlohmann::json::parse(f);
  units::ModelCache cache;
  render::PreparedView scratch;
  render::Frame frame;
  for (const auto& [name, m] : manifest.items()) {
    const auto ids = m["ids"].get<std::vector<int>>();
    units::UnitSpec s;
    s.chassis = ids[0], s.weapon = ids[1], s.armour = ids[2], s.reactor = ids[3];
    s.faction = m["faction_slot"].get<int>();
    s.counter = m["frame_counter"].get<int>();
    auto unit = units::build_unit(data.components, s, data.offsets);
    EXPECT_TRUE(unit) << name << ": " << unit.error().to_string();
    if (!unit) continue;
    auto us = units::unit_scene(data, unit.value(), cache);
    EXPECT_TRUE(us) << us.error().to_string();
    if (!us) continue;
    ++st.units;
    for (int facing = 0; facing < 8; ++facing) {
      const std::string file = name + "_f" + std::to_string(facing) + ".png";
      auto ref = io::read_indexed_png(dir + "/" + file);
      EXPECT_TRUE(ref) << ref.error().to_string();
      if (!ref) continue;
      render::ViewSpec spec = unit->view(m["zoom"].get<int>());
      if (light) spec.light = *light;
      spec.facing = facing;
      // us->scene is the first pass; the sheath's overlay (us->overlay) is not drawn here.
      render::render_view(us->scene, spec, scratch, frame, render::kOutIndex);
      const auto& want = ref->indices;
      EXPECT_EQ(frame.index.width(), want.width()) << file;
      EXPECT_EQ(frame.index.height(), want.height()) << file;
      if (frame.index.width() != want.width() || frame.index.height() != want.height()) continue;
      int diff = 0;
      for (int y = 0; y < want.height(); ++y)
        for (int x = 0; x < want.width(); ++x)
          diff += (frame.coverage.at(x, y) ? frame.index.at(x, y) : 0) != want.at(x, y);
      ++st.images;
      st.exact += diff == 0;
      st.differing += diff;
      const auto tie = ties.find(file);
      if (diff || tie != ties.end())
        std::printf("differs: %s/%s: %d px%s\n", dir.c_str(), file.c_str(), diff, tie != ties.end() ? " (listed tie)" : "");
      EXPECT_LE(diff, tie != ties.end() ? tie->second : 0) << file;
    }
  }
  std::printf("unit refs %s: %d of %d images identical, %lld differing pixels in all\n", dir.c_str(), st.exact,
              st.images, st.differing);
  return st;
}

const units::UnitData* unit_data() {
  static const std::optional<units::UnitData> d = []() -> std::optional<units::UnitData> {
    auto r = units::load_unit_data(test::smac_dir());
    EXPECT_TRUE(r) << r.error().to_string();
    return r ? std::optional<units::UnitData>(std::move(r.value())) : std::nullopt;
  }();
  return d ? &*d : nullptr;
}

#define NEED_REFS(sub)                                                                         \
  const std::string smac = test::smac_dir(), refs = test::refs_dir();                          \
  if (smac.empty() || refs.empty()) GTEST_SKIP() << "no ../shared/testdata/smac or engine-refs"; \
  if (!std::ifstream(refs + "/" sub "/manifest.json")) GTEST_SKIP() << "no engine-refs/" sub;  \
  const units::UnitData* data = unit_data();                                                  \
  ASSERT_NE(data, nullptr)

// The light `cvrsplat unit --smac` uses by default is the shipped folder's.
TEST(UnitRefs, ShippedSystemTxtGivesTheShippedLight) {
  NEED_REFS("shipped-light/units");
  std::string note;
  auto l = units::system_light(*data, note);
  ASSERT_TRUE(l) << l.error().to_string();
  EXPECT_TRUE(note.empty()) << note;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(std::bit_cast<uint32_t>((*l)[i]), std::bit_cast<uint32_t>(render::kShippedLight[i]));
}

TEST(UnitRefs, MatrixUnitsMatchTheGameAtTheDefaultLight) {
  NEED_REFS("shipped-light/units-matrix");
  const RefStats st = check_units(*data, refs + "/shipped-light/units-matrix", std::nullopt, kMatrixTies);
  EXPECT_EQ(st.units, 246);
  EXPECT_EQ(st.images, 246 * 8);
}

TEST(UnitRefs, ShippedLightUnitsMatchTheGameAtTheDefaultLight) {
  NEED_REFS("shipped-light/units");
  EXPECT_EQ(check_units(*data, refs + "/shipped-light/units", std::nullopt, kUnitTies).images, 58 * 8);
}

TEST(UnitRefs, BuiltinLightUnitsMatchTheGameWithLightBuiltin) {
  NEED_REFS("units");
  EXPECT_EQ(check_units(*data, refs + "/units", render::kBuiltinLight, kUnitTies).images, 58 * 8);
}

// The pixels of the listed tie: identical in the three Terraforming units of
// the matrix (position, depth, index), drawn by the game in two of them.
TEST(UnitRefs, TerraformerTieIsADrawTheGameMakesElsewhere) {
  NEED_REFS("shipped-light/units-matrix");
  const std::string dir = refs + "/shipped-light/units-matrix/";
  units::ModelCache cache;
  struct Drawn {
    std::vector<uint16_t> depth;
    std::vector<uint8_t> index, game;
  };
  auto draw = [&](int chassis, const std::string& name) {
    Drawn d;
    units::UnitSpec s;
    s.chassis = chassis, s.weapon = 15, s.armour = 0, s.reactor = 1, s.faction = 1;
    auto unit = units::build_unit(data->components, s, data->offsets);
    EXPECT_TRUE(unit) << name;
    if (!unit) return d;
    auto us = units::unit_scene(*data, unit.value(), cache);
    EXPECT_TRUE(us) << name;
    if (!us) return d;
    render::ViewSpec spec = unit->view(0);
    spec.facing = 6;
    const render::Frame f = render::render_view(us->scene, spec, render::kOutIndex);
    auto ref = io::read_indexed_png(dir + name + "-Terraforming_Unit-No_Armor-Fission_Reactor-slot1_f6.png");
    EXPECT_TRUE(ref) << name;
    for (int y = 27; y <= 29 && ref; ++y) {
      EXPECT_TRUE(f.coverage.at(98, y)) << name << " y " << y;
      d.depth.push_back(f.depth.at(98, y));
      d.index.push_back(f.index.at(98, y));
      d.game.push_back(ref->indices.at(98, y));
    }
    return d;
  };
  const Drawn gravship = draw(units::kGravship, "Gravship"), speeder = draw(units::kSpeeder, "Speeder"),
              copter = draw(units::kCopter, "Copter");
  ASSERT_EQ(gravship.depth.size(), 3u);
  EXPECT_EQ(speeder.depth, gravship.depth);
  EXPECT_EQ(copter.depth, gravship.depth);
  EXPECT_EQ(speeder.index, gravship.index);
  EXPECT_EQ(copter.index, gravship.index);
  EXPECT_EQ(speeder.game, gravship.index) << "the game draws them in the Speeder";
  EXPECT_EQ(copter.game, gravship.index) << "the game draws them in the Copter";
  EXPECT_EQ(gravship.game, std::vector<uint8_t>(3, 0)) << "and leaves them empty in the Gravship";
}

}  // namespace
}  // namespace cvrsplat
