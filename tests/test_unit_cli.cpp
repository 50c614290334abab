// `cvrsplat unit` and `cvrsplat units` end to end: the built binary on the
// real game folder. unit --views PNGs must hold the game's indices (the
// engine-refs unit images), its JSON the parts list; a sheet lists its parts
// in meta.cvrsplat.sources; bad names are usage errors (2), a missing part
// file an input error (1) naming the unit and the file; `units --chassis
// speeder` writes one sheet per allowed design and an index of them all;
// the default light is the game folder's system.txt, read as the game does.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/png_io.h"
#include "tests/png_check.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string output;
};

// Runs `cvrsplat ARGS`, stdout and stderr captured through a file.
CliRun run_cvrsplat(const std::string& args, const fs::path& dir) {
  const fs::path log = dir / "log.txt";
  const std::string cmd = std::string(CVRSPLAT_EXE) + " " + args + " > '" + log.string() + "' 2>&1";
  const int st = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  return r;
}

// Pixels of a --views PNG whose index differs from the reference image REF.
int views_differ(const io::IndexedImage& mine, const std::string& ref_path) {
  auto ref = io::read_indexed_png(ref_path);
  EXPECT_TRUE(ref) << ref.error().to_string();
  if (!ref || mine.indices.width() != ref->indices.width() || mine.indices.height() != ref->indices.height())
    return -1;
  int diff = 0;
  for (int y = 0; y < ref->indices.height(); ++y)
    for (int x = 0; x < ref->indices.width(); ++x) {
      // Undrawn pixels are the PNG's transparent index; the reference writes 0 there.
      const uint8_t m = mine.indices.at(x, y);
      diff += (mine.alpha[m] == 0 ? 0 : m) != ref->indices.at(x, y);
    }
  return diff;
}

// A game folder at DIR: links to every file of SMAC but system.txt, which is
// SMAC's with its #VEH_LIGHT_DIR_MAP line and the next replaced by LIGHT.
void modded_folder(const std::string& smac, const fs::path& dir, const std::string& light) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string sys;
  for (const auto& e : fs::directory_iterator(smac)) {
    std::string lower = e.path().filename().string();
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower != "system.txt") {
      fs::create_symlink(e.path(), dir / e.path().filename());
      continue;
    }
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    sys = ss.str();
  }
  const size_t key = sys.find("#VEH_LIGHT_DIR_MAP");
  ASSERT_NE(key, std::string::npos);
  const size_t numbers_end = sys.find('\n', sys.find('\n', key) + 1);
  sys.replace(key, numbers_end == std::string::npos ? std::string::npos : numbers_end + 1 - key, light);
  std::ofstream(dir / "system.txt", std::ios::binary) << sys;
}

TEST(UnitCli, DefaultLightIsTheFoldersSystemTxt) {
  const std::string smac = test::smac_dir(), refs = test::refs_dir();
  if (smac.empty() || refs.empty()) GTEST_SKIP() << "no ../shared/testdata/smac or engine-refs";
  const fs::path root = fs::path(test::binary_dir()) / "unit_cli_light", out = root / "out", game = root / "game";
  const std::string views = " -o '" + out.string() + "' --views --facings 0,3 --chassis speeder --weapon laser --armour synthmetal";
  const std::string name = "Speeder-Laser-Synthmetal_Armor-Fission_Plant-slot1";
  const std::string ref = "Speeder-Laser-Synthmetal_Armor-Fission_Reactor-slot1_f";
  const auto differ = [&](const std::string& set, int f) {
    auto mine = io::read_indexed_png((out / (name + "_f" + std::to_string(f) + ".png")).string());
    EXPECT_TRUE(mine) << mine.error().to_string();
    return mine ? views_differ(mine.value(), refs + set + ref + std::to_string(f) + ".png") : -1;
  };
  // Lower-case key, CR LF, decimals truncated as atoi does: the shipped 6, 4, 15.
  modded_folder(smac, game, "#veh_light_dir_map\r\n6.9, 4.2, 15.7\r\n");
  CliRun r = run_cvrsplat("unit --smac '" + game.string() + "'" + views, root);
  ASSERT_EQ(r.code, 0) << r.output;
  for (int f : {0, 3}) EXPECT_EQ(differ("/shipped-light/units/", f), 0) << f;
  // --light builtin replaces it: the top-level references.
  r = run_cvrsplat("unit --smac '" + game.string() + "' --light builtin" + views, root);
  ASSERT_EQ(r.code, 0) << r.output;
  for (int f : {0, 3}) EXPECT_EQ(differ("/units/", f), 0) << f;
  // No key: the exe's built-in light, with a note.
  modded_folder(smac, game, "");
  r = run_cvrsplat("unit --smac '" + game.string() + "'" + views, root);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("no #VEH_LIGHT_DIR_MAP"), std::string::npos) << r.output;
  for (int f : {0, 3}) EXPECT_EQ(differ("/units/", f), 0) << f;
  // 0, 0, 0: an input error naming the file and the line.
  modded_folder(smac, game, "#VEH_LIGHT_DIR_MAP\n0, 0, 0\n");
  r = run_cvrsplat("unit --smac '" + game.string() + "'" + views, root);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("system.txt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("#VEH_LIGHT_DIR_MAP line "), std::string::npos) << r.output;
  // ... unless --light replaces it.
  r = run_cvrsplat("unit --smac '" + game.string() + "' --light 6,4,15" + views, root);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(differ("/shipped-light/units/", 3), 0);
  fs::remove_all(root);
}

TEST(UnitCli, SpeederLaserMatchesTheGameAndListsItsParts) {
  const std::string smac = test::smac_dir(), refs = test::refs_dir();
  if (smac.empty() || refs.empty()) GTEST_SKIP() << "no ../shared/testdata/smac or engine-refs";
  const fs::path out = fs::path(test::binary_dir()) / "unit_cli_out";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string base = "--smac '" + smac + "' -o '" + out.string() + "'";
  const CliRun ok =
      run_cvrsplat("unit " + base + " --views --chassis SPEEDER --weapon laser --armour synthmetal --reactor fission", out);
  ASSERT_EQ(ok.code, 0) << ok.output;
  const std::string name = "Speeder-Laser-Synthmetal_Armor-Fission_Plant-slot1";
  for (int f = 0; f < 8; ++f) {
    auto mine = test::read_png_indexed((out / (name + "_f" + std::to_string(f) + ".png")).string());
    ASSERT_TRUE(mine) << mine.error().to_string();
    EXPECT_EQ(views_differ(mine.value(), refs + "/shipped-light/units/Speeder-Laser-Synthmetal_Armor-Fission_Reactor-slot1_f" +
                                        std::to_string(f) + ".png"), 0) << "facing " << f;
  }
  std::ifstream jf(out / (name + ".unit.json"));
  ASSERT_TRUE(jf);
  const auto j = nlohmann::json::parse(jf);
  EXPECT_EQ(j["parts"].size(), 13u);
  EXPECT_EQ(j["parts"][2]["file"], "VGMCP.cvr");
  EXPECT_EQ(j["parts"][2]["variant"], "add_object_table");
  EXPECT_EQ(j["parts"][2]["table"], "faction");
  EXPECT_EQ(j["slot_name"], "GAIAN GREEN");

  const CliRun bad = run_cvrsplat("unit " + base + " --chassis speeder --weapon phaser --armour synthmetal", out);
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("Singularity Laser"), std::string::npos) << bad.output;
  const CliRun slot = run_cvrsplat("unit " + base + " --chassis speeder --weapon laser --armour synthmetal --faction 9", out);
  EXPECT_EQ(slot.code, 2) << slot.output;
  const CliRun missing = run_cvrsplat("unit " + base + " --chassis foil --weapon laser --armour synthmetal", out);
  EXPECT_EQ(missing.code, 1) << missing.output;
  EXPECT_NE(missing.output.find("Foil-Laser"), std::string::npos) << missing.output;
  EXPECT_NE(missing.output.find("VFL.cvr"), std::string::npos) << missing.output;
}

TEST(UnitCli, SheetListsThePartsInItsMeta) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  const fs::path out = fs::path(test::binary_dir()) / "unit_cli_sheet";
  fs::remove_all(out);
  fs::create_directories(out);
  const CliRun r = run_cvrsplat("unit --smac '" + smac + "' -o '" + out.string() +
                                    "' --no-progress --indexed --animate --chassis infantry --weapon laser --armour photon",
                                out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string name = "Infantry-Laser-Photon_Wall-Fission_Plant-slot1";
  for (const char* suffix : {".png", "_indexed.png", ".unit.json"}) EXPECT_TRUE(fs::exists(out / (name + suffix))) << suffix;
  std::ifstream jf(out / (name + ".json"));
  ASSERT_TRUE(jf);
  const auto j = nlohmann::json::parse(jf);
  const auto& sources = j["meta"]["cvrsplat"]["sources"];
  ASSERT_EQ(sources.size(), 6u);  // VI VW01 VGMT VGMTP viptawal viptr00 (no class-2 file)
  EXPECT_EQ(fs::path(sources[4]["file"].get<std::string>()).filename(), "Viptawal.cvr");
  EXPECT_EQ(j["frames"].size(), 8u * 15u);  // counters 0..14: VI's cnt % 15
}

TEST(UnitCli, UnitsSpeederWritesEveryAllowedDesignAndAnIndex) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  const fs::path out = fs::path(test::binary_dir()) / "units_cli_speeder";
  fs::remove_all(out);
  fs::create_directories(out);
  const CliRun r = run_cvrsplat("units --smac '" + smac + "' -o '" + out.string() + "' --chassis speeder --no-progress", out);
  // Some designs need files the test data lacks (VW02, vpt): those fail, the others are written.
  EXPECT_EQ(r.code, 1) << r.output;
  std::ifstream jf(out / "index.json");
  ASSERT_TRUE(jf) << r.output;
  const auto index = nlohmann::json::parse(jf);
  ASSERT_EQ(index["units"].size(), 18u * 10u * 4u);  // units::unit_catalogue's speeders
  int ok = 0, failed = 0;
  for (const auto& u : index["units"]) {
    if (u.contains("error")) {
      ++failed;
      EXPECT_NE(u["error"].get<std::string>().find("missing"), std::string::npos) << u.dump();
      EXPECT_EQ(u["error_kind"], "not_found") << u.dump();
      EXPECT_EQ(u["error_stage"], "input") << u.dump();
      continue;
    }
    ++ok;
    ASSERT_EQ(u["files"].size(), 3u) << u.dump();
    for (const auto& f : u["files"]) EXPECT_TRUE(fs::exists(out / f.get<std::string>())) << f;
  }
  EXPECT_EQ(ok, index["ok"].get<int>());
  EXPECT_EQ(failed, index["failed"].get<int>());
  EXPECT_GT(ok, 0);
  std::printf("units --chassis speeder: %d sheets, %d designs lack files\n", ok, failed);
}

// unit: --armour left out or "none" is No Armor, the reactor the first;
// --facings all, --frames and --shadow-alpha shape the sheet as in `sheet`.
TEST(UnitCli, DefaultsAndSheetShape) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  const fs::path out = fs::path(test::binary_dir()) / "unit_cli_defaults";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string base = "unit --smac '" + smac + "' -o '" + out.string() + "' --no-progress --chassis speeder "
                           "--weapon laser";
  const CliRun plain = run_cvrsplat(base, out);
  ASSERT_EQ(plain.code, 0) << plain.output;
  const std::string name = "Speeder-Laser-No_Armor-Fission_Plant-slot1";
  ASSERT_TRUE(fs::exists(out / (name + ".json"))) << plain.output;
  const CliRun none = run_cvrsplat(base + " --armour none --facings all --frames 0 --composite --shadow-alpha 200", out);
  ASSERT_EQ(none.code, 0) << none.output;
  const auto j = nlohmann::json::parse(std::ifstream(out / (name + ".json")));
  EXPECT_EQ(j["frames"].size(), 8u);
  EXPECT_EQ(j["meta"]["cvrsplat"]["shadow"]["alpha"], 200);
  EXPECT_EQ(run_cvrsplat(base + " --facings 9", out).code, 2);
  EXPECT_EQ(run_cvrsplat(base + " --frames 3-1", out).code, 2);
}

// units --list prints what the filter selects and writes nothing; --ability
// keeps the designs that can carry it.
TEST(UnitCli, UnitsListAndAbilityFilter) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  const fs::path out = fs::path(test::binary_dir()) / "units_cli_list";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string base = "units --smac '" + smac + "' --chassis speeder --weapon laser";
  const CliRun list = run_cvrsplat(base + " --list", out);
  ASSERT_EQ(list.code, 0) << list.output;
  std::istringstream in(list.output);
  std::string line;
  int designs = 0;
  while (std::getline(in, line))
    if (line.rfind("Speeder-Laser-", 0) == 0) ++designs;
  EXPECT_EQ(designs, 10 * 4);  // 10 armours x 4 reactors
  EXPECT_FALSE(fs::exists(out / "index.json"));
  const CliRun dry = run_cvrsplat(base + " --dry-run --ability 'Deep Radar'", out);
  ASSERT_EQ(dry.code, 0) << dry.output;
  EXPECT_NE(dry.output.find("Speeder-Laser-No_Armor-Fission_Plant-Deep_Radar-slot1"), std::string::npos) << dry.output;
  EXPECT_EQ(run_cvrsplat(base + " --list --ability nosuchability", out).code, 2);
}

}  // namespace
}  // namespace cvrsplat
