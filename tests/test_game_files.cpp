// units/pcx, units/game_text, units/game_dir: hand-made fixtures, then the
// shipped files (skipped when ../shared/testdata/smac is absent).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/cvr_read.h"
#include "units/game_dir.h"
#include "units/game_text.h"
#include "units/pcx.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

using test::Bytes;

std::vector<uint8_t> pcx_fixture(uint16_t xmax, uint16_t ymax) {
  Bytes b;
  b.u8(0x0A).u8(5).u8(1).u8(8).u16(0).u16(0).u16(xmax).u16(ymax).u16(72).u16(72);
  b.zeros(48).u8(0).u8(1).u16(static_cast<uint16_t>(xmax + 1)).u16(1).zeros(58);
  EXPECT_EQ(b.size(), units::kPcxHeaderSize);
  b.zeros(10).u8(0x0C);  // 10 bytes of "pixels", then the palette marker
  for (int i = 0; i < 256; ++i) b.u8(static_cast<uint8_t>(i)).u8(static_cast<uint8_t>(255 - i)).u8(7);
  return b.b;
}

TEST(Pcx, ReadsThePaletteAfterTheMarker) {
  const auto bytes = pcx_fixture(3, 1);
  auto p = units::read_pcx_palette(bytes, "fixture.pcx");
  ASSERT_TRUE(p) << p.error().to_string();
  EXPECT_EQ(p->width, 4u);
  EXPECT_EQ(p->height, 2u);
  EXPECT_EQ(p->colours[0], (units::Rgb{0, 255, 7}));
  EXPECT_EQ(p->colours[200], (units::Rgb{200, 55, 7}));
}

TEST(Pcx, RejectsBadHeadersWithOffsets) {
  auto bytes = pcx_fixture(3, 1);
  auto bad = bytes;
  bad[0] = 0x0B;
  auto r = units::read_pcx_palette(bad, "x.pcx");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().offset, 0u);
  EXPECT_EQ(r.error().file, "x.pcx");
  bad = bytes, bad[3] = 4;
  EXPECT_FALSE(units::read_pcx_palette(bad));
  bad = bytes, bad[65] = 3;
  EXPECT_FALSE(units::read_pcx_palette(bad));
  bad = bytes, bad[bytes.size() - 769] = 0;
  r = units::read_pcx_palette(bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().offset, bytes.size() - 769);
  EXPECT_FALSE(units::read_pcx_palette(std::span(bytes).first(500)));
  bad = bytes, bad[4] = 5;  // xmin 5 > xmax 3
  r = units::read_pcx_palette(bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().offset, 4u);
}

const char* kSystemFixture =
    "; comment\r\n"
    "#VEHICLECOLORING\r\n"
    "95,  ALIEN RED\r\n142, GAIAN GREEN\r\n250, LABYRINTH BLUE  ;was 208\r\n62, A\r\n241, B\r\n70, C\r\n"
    "219, D\r\n227, E\r\n"
    "\r\n"
    "#ARMORCOLORING\r\n95, P\r\n233, S\r\n88, N\r\n70, AM\r\n\r\n"
    "#ARMORCOLORING_TRANS\r\n62, 30, 60, SHEATH\r\n\r\n"
    "#VEH_LIGHT_DIR_MAP\r\n6, 4, 15\r\n";

TEST(GameText, SectionsRowsAndLines) {
  const auto gt = units::parse_game_text(kSystemFixture, "system.txt");
  const auto* s = gt.find("vehiclecoloring");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->line, 2);
  ASSERT_EQ(s->rows.size(), 8u);
  EXPECT_EQ(s->rows[0].line, 3);
  EXPECT_EQ(s->rows[2].fields, (std::vector<std::string>{"250", "LABYRINTH BLUE  ;was 208"}));
  EXPECT_EQ(gt.find("NOPE"), nullptr);
}

TEST(GameText, SystemColoursAddTen) {
  auto sys = units::parse_system_txt(kSystemFixture, "system.txt");
  ASSERT_TRUE(sys) << sys.error().to_string();
  EXPECT_EQ(sys->vehicle[2], 250);
  EXPECT_EQ(sys->slot_names[2], "LABYRINTH BLUE");
  EXPECT_EQ(units::SystemColours::game_index(sys->vehicle[2]), 4);  // 260 & 0xff
  EXPECT_EQ(sys->armour[1], 233);
  EXPECT_EQ(sys->trans_colour, 62);
  EXPECT_EQ(sys->trans_end, 60);
  ASSERT_TRUE(sys->light_dir);
  EXPECT_EQ(sys->light_dir->xyz, (std::array<int, 3>{6, 4, 15}));
  EXPECT_EQ(sys->light_dir->line, 22);
}

// #VEH_LIGHT_DIR_MAP as the game reads it (engine-details §7, "The shipped light").
std::array<int, 3> light_of(const std::string& text) {
  const auto l = units::parse_light_dir(text);
  return l ? l->xyz : std::array<int, 3>{-99, -99, -99};
}

TEST(GameText, LightDirIsXYZInOrderWithSignsAsWritten) {
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n6, 4, 15\n"), (std::array<int, 3>{6, 4, 15}));
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n15,4,6\n"), (std::array<int, 3>{15, 4, 6}));
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n-1, 1, -1\n"), (std::array<int, 3>{-1, 1, -1}));
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n+3,  -0 , 2"), (std::array<int, 3>{3, 0, 2}));  // no final newline
}

TEST(GameText, LightDirNumbersTruncateLikeAtoi) {
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n6.5, 4.9, -15.99\n"), (std::array<int, 3>{6, 4, -15}));
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n6 ;x, 4abc, 15 ; the sun\n"), (std::array<int, 3>{6, 4, 15}));
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n0x10, 0b101, 0d7\n"), (std::array<int, 3>{16, 5, 7}));
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n6, 4\n"), (std::array<int, 3>{6, 4, 0}));  // missing z reads 0
  EXPECT_EQ(light_of("#VEH_LIGHT_DIR_MAP\n99999999999, -99999999999, x\n"),
            (std::array<int, 3>{2147483647, -2147483647 - 1, 0}));
}

TEST(GameText, LightDirKeyInAnyCaseAndAnyLineEnd) {
  EXPECT_EQ(light_of("#veh_light_dir_map\r\n6, 4, 15\r\n"), (std::array<int, 3>{6, 4, 15}));
  EXPECT_EQ(light_of("#Veh_Light_Dir_Map  ; the sun\n6, 4, 15"), (std::array<int, 3>{6, 4, 15}));
  EXPECT_EQ(light_of("x\r\n#VEH_LIGHT_DIR_MAP\r\n1, 2, 3\r\n#VEH_LIGHT_DIR_MAP\r\n4, 5, 6\r\n"),
            (std::array<int, 3>{1, 2, 3}))
      << "the first key counts";
  const auto l = units::parse_light_dir("; c\n\n#VEH_LIGHT_DIR_MAP\r\n0, 0, 0\r\n");
  ASSERT_TRUE(l);
  EXPECT_EQ(l->xyz, (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(l->line, 4);
  EXPECT_EQ(l->offset, 25u);
}

TEST(GameText, LightDirMissingKeyIsNotAnError) {
  EXPECT_FALSE(units::parse_light_dir("#VEHICLECOLORING\n95\n"));
  EXPECT_FALSE(units::parse_light_dir(""));
  EXPECT_FALSE(units::parse_light_dir("#VEH_LIGHT_DIR\n6, 4, 15\n"));
  std::string text = kSystemFixture;
  text.resize(text.find("#VEH_LIGHT_DIR_MAP"));
  auto sys = units::parse_system_txt(text, "system.txt");
  ASSERT_TRUE(sys) << sys.error().to_string();
  EXPECT_FALSE(sys->light_dir);
}

TEST(GameText, ErrorsNameFileSectionAndLine) {
  std::string text = kSystemFixture;
  text.replace(text.find("241"), 3, "2x1");
  auto sys = units::parse_system_txt(text, "system.txt");
  ASSERT_FALSE(sys);
  EXPECT_EQ(sys.error().kind, core::ErrorKind::format);
  EXPECT_EQ(sys.error().file, "system.txt");
  EXPECT_EQ(sys.error().chunk_path, "#VEHICLECOLORING line 7");
  EXPECT_NE(sys.error().message.find("2x1"), std::string::npos);
  EXPECT_EQ(sys.error().offset, text.find("2x1"));

  std::string short_list = kSystemFixture;
  short_list.erase(short_list.find("227, E\r\n"), 8);
  sys = units::parse_system_txt(short_list, "system.txt");
  ASSERT_FALSE(sys);
  EXPECT_EQ(sys.error().chunk_path, "#VEHICLECOLORING line 2");
  EXPECT_EQ(sys.error().kind, core::ErrorKind::format);
  EXPECT_FALSE(units::parse_system_txt("#VEHICLECOLORING\n1\n", "s"));
  auto empty = units::parse_alpha_txt("", "a");
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().kind, core::ErrorKind::not_found);  // no #CHASSIS section
  EXPECT_EQ(empty.error().chunk_path, "#CHASSIS");
}

TEST(GameDir, FindsNamesIgnoringCase) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(test::binary_dir()) / "game_dir_fixture";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "VBp.cvr") << "x";
  std::ofstream(dir / "palette.PCX") << "y";
  auto gd = units::GameDir::open(dir.string());
  ASSERT_TRUE(gd) << gd.error().to_string();
  EXPECT_EQ(fs::path(gd->find("VBP.CVR")).filename(), "VBp.cvr");
  EXPECT_EQ(fs::path(gd->find("Palette.pcx")).filename(), "palette.PCX");
  EXPECT_TRUE(gd->find("VM.cvr").empty());
  auto missing = gd->require("VM.cvr", "unit Missile");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().kind, core::ErrorKind::not_found);
  EXPECT_NE(missing.error().message.find("VM.cvr"), std::string::npos);
  EXPECT_NE(missing.error().message.find("unit Missile"), std::string::npos);
  auto bytes = gd->read("vbp.cvr");
  ASSERT_TRUE(bytes);
  EXPECT_EQ(bytes->size(), 1u);
  EXPECT_FALSE(units::GameDir::open((dir / "absent").string()));
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(RealGameFiles, SystemTxtGivesTheShippedValues) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  auto sys = units::parse_system_txt(slurp(test::find_ci(smac, "system.txt")), "system.txt");
  ASSERT_TRUE(sys) << sys.error().to_string();
  // engine-units §2.1: k = 105, 152, 4, 72, 251, 80, 229, 237; armour 105, 243, 98, 80; TRANS colour 72.
  const std::array<int, 8> k{105, 152, 4, 72, 251, 80, 229, 237};
  for (size_t i = 0; i < 8; ++i) EXPECT_EQ(units::SystemColours::game_index(sys->vehicle[i]), k[i]) << i;
  const std::array<int, 4> ka{105, 243, 98, 80};
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(units::SystemColours::game_index(sys->armour[i]), ka[i]) << i;
  EXPECT_EQ(units::SystemColours::game_index(sys->trans_colour), 72);
  EXPECT_EQ(sys->trans_begin, 30);
  EXPECT_EQ(sys->trans_end, 60);
  EXPECT_EQ(sys->slot_names[1], "GAIAN GREEN");
  ASSERT_TRUE(sys->light_dir);
  EXPECT_EQ(sys->light_dir->xyz, (std::array<int, 3>{6, 4, 15}));
}

TEST(RealGameFiles, AlphaTxtListsMatchEngineUnits1) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  auto a = units::parse_alpha_txt(slurp(test::find_ci(smac, "alpha.txt")), "alpha.txt");
  ASSERT_TRUE(a) << a.error().to_string();
  const std::vector<std::string> chassis{"Infantry", "Speeder", "Hovertank", "Foil",   "Cruiser",
                                         "Needlejet", "'Copter", "Gravship", "Missile"};
  ASSERT_EQ(a->chassis.size(), chassis.size());
  for (size_t i = 0; i < chassis.size(); ++i) EXPECT_EQ(a->chassis[i].name, chassis[i]);
  EXPECT_EQ(a->chassis[8].missile, 1);
  EXPECT_EQ(a->chassis[5].triad, units::kAir);
  ASSERT_EQ(a->weapons.size(), units::kWeaponRows);
  EXPECT_EQ(a->weapons[0].name, "Hand Weapons");
  EXPECT_EQ(a->weapons[11].name, "Singularity Laser");
  EXPECT_EQ(a->weapons[12].offence, -1);
  EXPECT_EQ(a->weapons[18].name, "Probe Team");
  EXPECT_EQ(a->weapons[18].mode, 11);
  EXPECT_EQ(a->weapons[20].name, "Conventional Payload");
  EXPECT_EQ(a->weapons[19].preq, "Disable");
  ASSERT_EQ(a->defenses.size(), units::kDefenseRows);
  EXPECT_EQ(a->defenses[0].rating, 1);
  EXPECT_EQ(a->defenses[9].name, "Psi Defense");
  EXPECT_EQ(a->reactors[0].short_name, "Fission");
  EXPECT_EQ(a->reactors[3].short_name, "Singularity");
  ASSERT_GE(a->abilities.size(), 22u);
  EXPECT_EQ(a->abilities[15].name, "Heavy Artillery");
  EXPECT_EQ(a->abilities[21].name, "Repair Bay");
  EXPECT_EQ(a->abilities[0].flags, 0b00000010111u);
  EXPECT_EQ(a->abilities[2].description, "Invisible; Ignores ZOCs");
  // engine-units §1: natives = #UNITS rows 8, 9, 10.
  ASSERT_GE(a->units.size(), 11u);
  EXPECT_EQ(a->units[8].name, "Mind Worms");
  EXPECT_EQ((std::array<int, 3>{a->units[8].chassis, a->units[8].weapon, a->units[8].armour}),
            (std::array<int, 3>{0, 12, 9}));
  EXPECT_EQ((std::array<int, 3>{a->units[9].chassis, a->units[9].weapon, a->units[9].armour}),
            (std::array<int, 3>{3, 12, 9}));
  EXPECT_EQ((std::array<int, 3>{a->units[10].chassis, a->units[10].weapon, a->units[10].armour}),
            (std::array<int, 3>{7, 12, 9}));
}

// Untrusted text and bytes: every truncation of the real files and random
// garbage parse to a value or an Error, never a crash (ASan checks the reads).
TEST(RealGameFiles, TruncatedAndGarbledInputsGiveErrors) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  const std::string alpha = slurp(test::find_ci(smac, "alpha.txt"));
  const std::string sys = slurp(test::find_ci(smac, "system.txt"));
  int errors = 0;
  for (size_t n = 0; n < alpha.size(); n += 211) errors += !units::parse_alpha_txt(alpha.substr(0, n), "a");
  for (size_t n = 0; n < sys.size(); n += 37) errors += !units::parse_system_txt(sys.substr(0, n), "s");
  EXPECT_GT(errors, 0);
  uint32_t seed = 12345;
  const auto next = [&seed] { return seed = seed * 1103515245u + 12345u; };
  for (int round = 0; round < 200; ++round) {
    std::string text = round % 2 ? alpha : sys;
    for (int k = 0; k < 40; ++k) text[next() % text.size()] = static_cast<char>(next() >> 8);
    (void)units::parse_alpha_txt(text, "a");
    (void)units::parse_system_txt(text, "s");
    std::vector<uint8_t> bytes(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(next() % text.size()));
    (void)units::read_pcx_palette(bytes, "p");
  }
}

TEST(RealGameFiles, PaletteHeader) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  auto bytes = core::read_file_bytes(test::find_ci(smac, "palette.pcx"));
  ASSERT_TRUE(bytes);
  auto p = units::read_pcx_palette(bytes.value(), "palette.pcx");
  ASSERT_TRUE(p) << p.error().to_string();
  EXPECT_EQ(p->width, 1024u);
  EXPECT_EQ(p->height, 768u);
}

}  // namespace
}  // namespace cvrsplat
