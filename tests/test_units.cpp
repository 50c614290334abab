// The unit catalogue (units/): part lists against the game's own
// builder (engine-refs/units/manifest.json) and against engine-details §5 by
// hand, the faction/armour tables recomputed by hand, the A*.cvr offsets, and
// the design rule. Real-data tests skip when ../shared/testdata is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <sstream>

#include "core/cvr_read.h"
#include "units/pcx.h"
#include "units/unit_assets.h"
#include "units/unit_builder.h"
#include "units/unit_catalogue.h"
#include "units/unit_scene.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

using units::PartTable;
using units::UnitPart;
using units::UnitSpec;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The folder's unit data, loaded once for all tests (nullptr without real data).
const units::UnitData* data() {
  static const std::optional<units::UnitData> d = []() -> std::optional<units::UnitData> {
    if (test::smac_dir().empty()) return std::nullopt;
    auto r = units::load_unit_data(test::smac_dir());
    EXPECT_TRUE(r) << r.error().to_string();
    if (!r) return std::nullopt;
    return std::move(r.value());
  }();
  return d ? &*d : nullptr;
}

#define NEED_DATA() \
  if (!data()) GTEST_SKIP() << "no ../shared/testdata/smac (alpha.txt, system.txt, palette.pcx, .cvr files)"

units::Unit build(const UnitSpec& s) {
  auto u = units::build_unit(data()->components, s, data()->offsets);
  EXPECT_TRUE(u) << u.error().to_string();
  return u ? u.value() : units::Unit{};
}

UnitSpec spec(int chassis, int weapon, int armour, int reactor, uint32_t abilities = 0, int counter = 0) {
  UnitSpec s;
  s.chassis = chassis, s.weapon = weapon, s.armour = armour, s.reactor = reactor;
  s.abilities = abilities, s.counter = counter;
  return s;
}

// "file[/F|/A|/L][O][@frame]" per part: F faction, A armour, L level table, O offset.
std::string describe(const std::vector<UnitPart>& parts) {
  std::string out;
  for (const auto& p : parts) {
    out += out.empty() ? "" : " ";
    out += lower(p.file.substr(0, p.file.size() - 4));
    std::string tag = p.table == PartTable::kFaction ? "F" : p.table == PartTable::kArmour ? "A"
                    : p.table == PartTable::kLevel   ? "L" : "";
    if (p.offset_from != units::PartOffset::kNone) tag += "O";
    if (!tag.empty()) out.append(1, '/').append(tag);
    if (p.frame) out.append(1, '@').append(std::to_string(p.frame));
  }
  return out;
}

// ---- against the game's own builder ----

// The colour table a manifest's part_tables entry names (units-matrix README).
std::string table_of(const UnitPart& p) {
  static const char* const kArmour[4] = {"0x78ca2c", "0x78e22c", "0x78fa2c", "0x79122c"};  // tints 2, 3, 6, 7
  if (p.table == PartTable::kFaction) return "0x7962fc";
  if (p.table == PartTable::kArmour) return kArmour[static_cast<int>(p.tint)];
  return p.table == PartTable::kOwn ? "null" : "level";
}

// Every unit of MANIFEST built by build_unit against the game builder's part
// list: variant, file, frame, and where the manifest records them, the
// sub-builder and the colour table. Returns the number of units.
int check_manifest_parts(const std::string& manifest_path) {
  std::ifstream f(manifest_path);
  EXPECT_TRUE(f) << manifest_path;
  if (!f) return 0;
  const auto manifest = nlohmann::json::parse(f);
  int units = 0;
  for (const auto& [name, m] : manifest.items()) {
    SCOPED_TRACE(name);
    const auto ids = m["ids"].get<std::vector<int>>();
    EXPECT_EQ(ids.size(), 4u);
    if (ids.size() != 4) continue;
    UnitSpec s = spec(ids[0], ids[1], ids[2], ids[3]);
    s.faction = m["faction_slot"].get<int>();
    s.counter = m["frame_counter"].get<int>();
    // The names are alpha.txt's (the manifest's reactor names are not; ids decide).
    const auto& comp = data()->components;
    EXPECT_EQ(comp.find_chassis(m["chassis"].get<std::string>()).value(), ids[0]);
    EXPECT_EQ(comp.find_weapon(m["weapon"].get<std::string>()).value(), ids[1]);
    EXPECT_EQ(comp.find_armour(m["armor"].get<std::string>()).value(), ids[2]);
    const units::Unit u = build(s);
    const auto& want = m["parts"];
    EXPECT_EQ(u.parts.size(), want.size()) << describe(u.parts);
    if (u.parts.size() != want.size()) continue;
    for (size_t i = 0; i < want.size(); ++i) {
      const UnitPart& p = u.parts[i];
      EXPECT_EQ(lower(p.file), lower(want[i][1].get<std::string>())) << i;
      EXPECT_EQ(units::variant_name(p.variant()), want[i][0].get<std::string>()) << i << " " << p.file;
      EXPECT_EQ(p.frame, want[i][2].get<int>()) << i;
      if (m.contains("part_builders")) {
        EXPECT_EQ(units::builder_name(p.builder), m["part_builders"][i].get<std::string>()) << i << " " << p.file;
      }
      if (m.contains("part_tables")) {
        const auto& t = m["part_tables"][i];
        EXPECT_EQ(table_of(p), t.is_null() ? "null" : t.get<std::string>()) << i << " " << p.file;
      }
    }
    // The sheath's overlay pass is ours alone (the references hold the first pass).
    EXPECT_EQ(u.overlay.empty(), s.armour != units::kArmourSheath);
    EXPECT_EQ(m.contains("sheath_overlay_pass"), s.armour == units::kArmourSheath);
    EXPECT_EQ(u.unit_scale(m["zoom"].get<int>()), m["unit_scale"].get<float>());
    ++units;
  }
  return units;
}

TEST(UnitCatalogue, ManifestPartListsAndScales) {
  NEED_DATA();
  const std::string refs = test::refs_dir();
  if (refs.empty()) GTEST_SKIP() << "no ../shared/testdata/engine-refs";
  EXPECT_EQ(check_manifest_parts(refs + "/units/manifest.json"), 58);
}

// engine-refs/shipped-light/units-matrix: every chassis × armour × reactor
// and every chassis × weapon whose files are all in the folder (246 units).
TEST(UnitCatalogue, MatrixPartListsBuildersAndTables) {
  NEED_DATA();
  const std::string dir = test::refs_dir() + "/shipped-light/units-matrix";
  if (test::refs_dir().empty() || !std::ifstream(dir + "/manifest.json")) GTEST_SKIP() << "no " << dir;
  EXPECT_EQ(check_manifest_parts(dir + "/manifest.json"), 246);
}

// ---- against engine-details §5, by hand ----

struct HandCase {
  const char* what;
  UnitSpec spec;
  const char* parts;
  const char* overlay = "";
};

TEST(UnitCatalogue, HandCheckedAgainstEngineDetails5) {
  NEED_DATA();
  const HandCase cases[] = {
      // one per chassis (§5.2), with the weapon (§5.3), armour (§5.4) and reactor (§5.5) stages
      {"infantry laser", spec(0, 1, 0, 1), "vi/O vw01/O vgmt vgmtp/F viptr00/O"},
      {"speeder laser synthmetal fusion", spec(1, 1, 1, 2),
       "vrcp01 vgmc vgmcp/F vb vbp/F vsp vsptb vsptf vlights vw01 va01 vspa01 vr01"},
      {"hovertank gatling", spec(2, 3, 0, 1), "vb vht-vbp/F vhtp/F vhttp/F vhta00 vhtta00 vlights/O vw04/O vr00"},
      {"foil transport synthmetal", spec(3, 16, 1, 1), "vrcp00 vgmc vgmcp/F vb vbp/F vfl vwntt va01 vr00"},
      {"cruiser missile launcher", spec(4, 4, 0, 1), "vb vbp/F vgmc vgmcp/F vcu vcup/F vcuw vcua00 vw03 vr00"},
      {"needlejet chaos", spec(5, 5, 0, 1), "vrcp00 vb vbp/F vgmc vgmcp/F vjtp/F vjt00 vw05 vr00"},
      {"copter supply synthmetal, counter 17", spec(6, 17, 1, 1, 0, 17),
       "vrcp00 vb vbp/F vgmc vgmcp/F vct vctp/F vctb@2 vwnst vct01 va01 vr00"},
      {"gravship colony", spec(7, 14, 0, 1), "vrcp00 vb vbp/F vgmc vgmcp/F vgs vgsp/F droplet/O vr00"},
      {"missile conventional, quantum", spec(8, 20, 0, 3), "vm vb vbp/F vpbr02"},
      {"missile planet buster", spec(8, 13, 0, 1), "vw13 vb vbp/F vpbr00"},
      // each non-combat module (§5.3)
      {"infantry colony", spec(0, 14, 1, 1), "vb vbp/F vcl vclt00 vlights drop droplet va01 vr00"},
      {"infantry formers, singularity", spec(0, 15, 0, 4), "vb vbp/F vcl vclt00 vlights vt vwntu vr03"},
      {"speeder formers", spec(1, 15, 0, 1), "vrcp00 vgmc vgmcp/F vb vbp/F vsp vsptb vsptf vlights vwntu vr00"},
      {"infantry supply", spec(0, 17, 0, 1), "vb vbp/F vcl vclt00 vlights vwnst vr00"},
      {"infantry artifact", spec(0, 19, 1, 1), "vwnaa va01 vr00"},
      {"speeder probe, no armour -> chassis 0, counter 16", spec(1, 18, 0, 1, 0, 16), "vpt/O@1 viptr00/O"},
      {"speeder probe synthmetal", spec(1, 18, 1, 1),
       "vrcp00 vgmc vgmcp/F vb vbp/F vsp vsptb vsptf vlights ptmod va01 vspa01 vr00"},
      {"copter probe", spec(6, 18, 0, 1), "vrcp00 vb vbp/F vgmc vgmcp/F vct vctp/F vctb vct00/F ptmod vr00"},
      // each special armour (§5.4)
      {"infantry laser photon, counter 16", spec(0, 1, 4, 1, 0, 16),
       "vi/O@1 vw01/O vgmt vgmtp/F viptawal/O@16 viptr00/O"},
      {"speeder laser photon", spec(1, 1, 4, 1),
       "vrcp00 vgmc vgmcp/F vb vbp/F vsp vsptb vsptf vlights vw01 a apwall vr00"},
      {"foil laser stasis", spec(3, 1, 8, 1), "vrcp00 vgmc vgmcp/F vb vbp/F vfl vw01 a asgen vr00"},
      {"gravship laser psi", spec(7, 1, 9, 1), "vrcp00 vb vbp/F vgmc vgmcp/F vgs vgsp/F vw01 a apsid vr00"},
      {"infantry laser psi", spec(0, 1, 9, 1), "vi/O vw01/O vgmt vgmtp/F viptapsi/O viptr00/O"},
      {"speeder laser plasma", spec(1, 1, 2, 1),
       "vrcp00 vgmc vgmcp/F vb vbp/F vsp vsptb vsptf vlights vw01 va01/A vspa01/A vr00"},
      {"hovertank laser silksteel", spec(2, 1, 3, 1), "vb vht-vbp/F vhtp/F vhttp/F vlights/O vw01/O vhta01/A vhtta01/A vr00"},
      {"needlejet laser neutronium", spec(5, 1, 6, 1), "vrcp00 vb vbp/F vgmc vgmcp/F vjtp/F vw01 va01/A vjt01/A vr00"},
      {"cruiser laser antimatter", spec(4, 1, 7, 1), "vb vbp/F vgmc vgmcp/F vcu vcup/F vcuw vw01 vcua01/A vr00"},
      {"copter laser antimatter", spec(6, 1, 7, 1), "vrcp00 vb vbp/F vgmc vgmcp/F vct vctp/F vctb vw01 vct01/A va01/A vr00"},
      {"needlejet laser probability sheath", spec(5, 1, 5, 1),
       "vrcp00 vb vbp/F vgmc vgmcp/F vjtp/F vw01 vr00", "va01/L vjt01/L"},
      {"infantry laser sheath", spec(0, 1, 5, 1), "vi/O vw01/O vgmt vgmtp/F viptr00/O", "vipta00/LO"},
      // the units-matrix README's armour table: hovertank Plasma Steel takes the 01 files
      // (tinted), Psi the 00 files twice, the sheath's first pass the 00 files
      {"hovertank laser plasma steel", spec(2, 1, 2, 1),
       "vb vht-vbp/F vhtp/F vhttp/F vlights/O vw01/O vhta01/A vhtta01/A vr00"},
      {"hovertank laser psi", spec(2, 1, 9, 1),
       "vb vht-vbp/F vhtp/F vhttp/F vhta00 vhtta00 vlights/O vw01/O a apsid vhta00 vhtta00 vr00"},
      {"hovertank laser photon", spec(2, 1, 4, 1),
       "vb vht-vbp/F vhtp/F vhttp/F vlights/O vw01/O a apwall vhta00 vhtta00 vr00"},
      {"hovertank laser sheath", spec(2, 1, 5, 1),
       "vb vht-vbp/F vhtp/F vhttp/F vlights/O vw01/O vhta00 vhtta00 vr00", "vhta00/L vhtta00/L"},
      {"copter laser psi", spec(6, 1, 9, 1),
       "vrcp00 vb vbp/F vgmc vgmcp/F vct vctp/F vctb vct00/F vw01 a apsid vct00 va01 vr00"},
      {"cruiser laser stasis", spec(4, 1, 8, 1), "vb vbp/F vgmc vgmcp/F vcu vcup/F vcuw vw01 a asgen vcua00 vr00"},
      {"speeder probe psi -> chassis 0", spec(1, 18, 9, 1), "vpt/O viptapsi/O viptr00/O"},
      // abilities (§5.6; Heavy Artillery also from the reactor builder, §5.5)
      {"speeder laser heavy artillery", spec(1, 1, 0, 1, 1u << 15),
       "vrcp00 vgmc vgmcp/F vb vbp/F vsp vsptb vsptf vlights vw01 vr00 vhr vhr"},
      {"infantry formers super former + drop pods", spec(0, 15, 0, 1, 1u | 1u << 4),
       "vb vbp/F vcl vclt00 vlights vt vwntu vr00 ssf ssf sdp"},
      {"hand weapons (no model)", spec(0, 0, 0, 1), "vi/O viptr00/O"},
  };
  for (const auto& c : cases) {
    const units::Unit u = build(c.spec);
    EXPECT_EQ(describe(u.parts), c.parts) << c.what;
    EXPECT_EQ(describe(u.overlay), c.overlay) << c.what;
  }
}

TEST(UnitCatalogue, NativesAndScaleTweaks) {
  NEED_DATA();
  UnitSpec s;
  s.native = units::kNativeMindWorms, s.counter = 7;
  units::Unit u = build(s);
  EXPECT_EQ(describe(u.parts), "nw@32");  // frame 30 + 7 % 5
  EXPECT_NEAR(u.unit_scale(0), 0.084, 1e-7);  // engine-units §2.5: 0.07 · 0.8 · 1.5
  s.native = units::kNativeIsle;  // (the documented values are rounded: compare to 1e-7)
  EXPECT_NEAR(build(s).unit_scale(0), 0.0525, 1e-7);
  s.native = units::kNativeLocusts, s.faction = 0;
  u = build(s);
  EXPECT_EQ(describe(u.parts), "nlc@7");
  EXPECT_NEAR(u.unit_scale(0), 0.0525, 1e-7);  // L = 1 from the proto-10 bonus
  // engine-units §2.4: speeder probe x10/8, infantry former x8/10, zoom 16 doubles.
  EXPECT_EQ(build(spec(1, 18, 1, 1)).unit_scale(0), 0.0875f);
  EXPECT_EQ(build(spec(0, 15, 1, 1)).unit_scale(0), 0.056f);
  EXPECT_EQ(build(spec(0, 2, 1, 1)).unit_scale(16), static_cast<float>(0.14f * 10 / 8.0));
  EXPECT_EQ(build(spec(4, 2, 1, 1)).unit_scale(0), 0.07f);
}

TEST(UnitCatalogue, NamesAreCaseInsensitive) {
  NEED_DATA();
  const auto& c = data()->components;
  EXPECT_EQ(c.find_chassis("COPTER").value(), 6);
  EXPECT_EQ(c.find_chassis("'copter").value(), 6);
  EXPECT_EQ(c.find_weapon("chaos_gun").value(), 5);
  EXPECT_EQ(c.find_weapon("Gatling").value(), 3);
  EXPECT_EQ(c.find_armour("synthmetal").value(), 1);
  EXPECT_EQ(c.find_armour("probability-sheath").value(), 5);
  EXPECT_EQ(c.find_reactor("fusion").value(), 2);
  EXPECT_EQ(c.find_reactor("Singularity Engine").value(), 4);
  EXPECT_EQ(c.find_ability("heavy artillery").value(), 15);
  EXPECT_EQ(c.find_armour("sheath").value(), 5);
  EXPECT_EQ(c.find_armour("steel").value(), 2);
  EXPECT_EQ(c.find_weapon("bolt").value(), 7);
  auto several = c.find_armour("armor");  // a word of several names: no one row, so unknown
  ASSERT_FALSE(several);
  EXPECT_EQ(several.error().kind, core::ErrorKind::not_found);
  EXPECT_FALSE(c.find_armour("arm"));  // words, not prefixes
  auto bad = c.find_weapon("phaser");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().kind, core::ErrorKind::not_found);
  EXPECT_NE(bad.error().message.find("Singularity Laser"), std::string::npos);
  EXPECT_EQ(c.chassis_name(6), "Copter");
  EXPECT_EQ(build(spec(1, 1, 1, 2)).name, "Speeder-Laser-Synthmetal_Armor-Fusion_Reactor-slot1");
}

// engine-details §7: the folder's #VEH_LIGHT_DIR_MAP, the built-in light
// without it (with a note), an error naming the file and line for 0, 0, 0.
TEST(UnitLight, SystemLightFromTheFoldersKey) {
  units::UnitData d;
  std::string note;
  auto l = units::system_light(d, note);
  ASSERT_TRUE(l);
  EXPECT_EQ(l.value(), render::kBuiltinLight);
  EXPECT_NE(note.find("no system.txt"), std::string::npos) << note;
  d.system_txt = "game/System.txt";
  l = units::system_light(d, note);
  ASSERT_TRUE(l);
  EXPECT_EQ(l.value(), render::kBuiltinLight);
  EXPECT_NE(note.find("game/System.txt has no #VEH_LIGHT_DIR_MAP"), std::string::npos) << note;
  d.light_dir = units::LightDir{{6, 4, 15}, 40, 1234};
  l = units::system_light(d, note);
  ASSERT_TRUE(l);
  EXPECT_EQ(l.value(), render::kShippedLight);
  EXPECT_TRUE(note.empty());
  d.light_dir->xyz = {-3, 0, 0};
  l = units::system_light(d, note);
  ASSERT_TRUE(l);
  EXPECT_EQ(l.value(), (core::Vec3f{-1, 0, 0}));
  d.light_dir->xyz = {0, 0, 0};
  l = units::system_light(d, note);
  ASSERT_FALSE(l);
  EXPECT_EQ(l.error().file, "game/System.txt");
  EXPECT_EQ(l.error().chunk_path, "#VEH_LIGHT_DIR_MAP line 40");
  EXPECT_EQ(l.error().offset, 1234u);
}

TEST(UnitCatalogue, RejectsBadIds) {
  NEED_DATA();
  const auto& comp = data()->components;
  UnitSpec native = spec(0, 1, 1, 1);
  native.native = 7;
  // Ids the caller chose wrongly: usage.
  for (const UnitSpec& s : {spec(9, 1, 1, 1), spec(0, 21, 1, 1), spec(0, 1, 10, 1), spec(0, 1, 1, 5),
                            spec(0, 1, 1, 1, 0, -1), native}) {
    auto u = units::build_unit(comp, s, {});
    ASSERT_FALSE(u);
    EXPECT_EQ(u.error().kind, core::ErrorKind::usage) << u.error().to_string();
  }
}

// ---- the design rule and the catalogue ----

TEST(UnitCatalogue, DesignRule) {
  NEED_DATA();
  const auto& comp = data()->components;
  EXPECT_TRUE(units::design_allowed(comp, spec(1, 1, 1, 2)));
  auto buster = units::design_allowed(comp, spec(1, 13, 0, 1));  // planet buster off the missile
  ASSERT_FALSE(buster);
  EXPECT_EQ(buster.error().kind, core::ErrorKind::usage);
  EXPECT_FALSE(units::design_allowed(comp, spec(8, 1, 0, 1)));   // laser on a missile
  EXPECT_FALSE(units::design_allowed(comp, spec(8, 20, 1, 1)));  // armoured missile
  EXPECT_TRUE(units::design_allowed(comp, spec(8, 20, 0, 1)));
  EXPECT_FALSE(units::design_allowed(comp, spec(0, 19, 0, 1)));  // the artifact: Disable
  EXPECT_FALSE(units::design_allowed(comp, spec(0, 1, 0, 0)));   // no reactor
  EXPECT_TRUE(units::design_allowed(comp, spec(0, 15, 0, 1, 1u)));        // super former on formers
  EXPECT_FALSE(units::design_allowed(comp, spec(0, 1, 0, 1, 1u)));        // ... not on a laser
  EXPECT_FALSE(units::design_allowed(comp, spec(0, 1, 0, 1, 1u << 7)));   // carrier deck: sea, transport
  EXPECT_TRUE(units::design_allowed(comp, spec(4, 16, 0, 1, 1u << 7)));
  EXPECT_FALSE(units::design_allowed(comp, spec(3, 1, 0, 1, 1u << 3)));   // amphibious pods: land only
  EXPECT_TRUE(units::design_allowed(comp, spec(0, 1, 0, 1, 1u << 15)));

  units::CatalogueFilter f;
  f.chassis = {units::kSpeeder};
  const auto speeders = units::unit_catalogue(comp, f);
  EXPECT_EQ(speeders.size(), 18u * 10u * 4u);  // 21 weapons minus 2 payloads and the artifact
  f.chassis = {units::kMissile};
  EXPECT_EQ(units::unit_catalogue(comp, f).size(), 2u * 4u);
  f.chassis = {};
  f.natives = true;
  const auto all = units::unit_catalogue(comp, f);
  EXPECT_EQ(all.size(), 8u * 720u + 8u + 3u);
  size_t built = 0;
  for (const auto& s : all) {
    auto u = units::build_unit(comp, s, data()->offsets);
    ASSERT_TRUE(u) << u.error().to_string();
    EXPECT_FALSE(u->parts.empty()) << u->name;
    built += u ? 1 : 0;
  }
  EXPECT_EQ(built, all.size());
}

// ---- colour tables, recomputed by hand ----

struct HandPalette {
  std::array<units::Rgb, 256> rgb{};
};

HandPalette hand_palette() {
  // engine-details §7: PCX colour i at game index i+10; Windows static colours around them.
  HandPalette p;
  auto bytes = core::read_file_bytes(test::find_ci(test::smac_dir(), "palette.pcx"));
  EXPECT_TRUE(bytes);
  const uint8_t* pcx = bytes->data() + bytes->size() - 768;
  for (int i = 0; i < 236; ++i) p.rgb[i + 10] = {pcx[3 * i], pcx[3 * i + 1], pcx[3 * i + 2]};
  const uint8_t st[20][3] = {{0, 0, 0},       {128, 0, 0},     {0, 128, 0},     {128, 128, 0},   {0, 0, 128},
                             {128, 0, 128},   {0, 128, 128},   {192, 192, 192}, {192, 220, 192}, {166, 202, 240},
                             {255, 251, 240}, {160, 160, 164}, {128, 128, 128}, {255, 0, 0},     {0, 255, 0},
                             {255, 255, 0},   {0, 0, 255},     {255, 0, 255},   {0, 255, 255},   {255, 255, 255}};
  for (int i = 0; i < 20; ++i) p.rgb[i < 10 ? i : 236 + i] = {st[i][0], st[i][1], st[i][2]};
  return p;
}

uint8_t hand_tint(const HandPalette& pal, uint8_t base, uint8_t k) {
  double want[3];
  for (int ch = 0; ch < 3; ++ch) want[ch] = std::trunc(pal.rgb[base][ch] * pal.rgb[k][ch] / 255.0);
  int best = -1;
  double best_d = 1e30;
  for (int i = 0; i < 256; ++i) {
    double d = 0;
    for (int ch = 0; ch < 3; ++ch) d += (pal.rgb[i][ch] - want[ch]) * (pal.rgb[i][ch] - want[ch]);
    if (d < best_d) best_d = d, best = i;
  }
  return static_cast<uint8_t>(best);
}

TEST(UnitColours, FactionAndArmourEntriesByHand) {
  NEED_DATA();
  auto vbp = core::load_cvr(test::find_ci(test::smac_dir(), "VBp.cvr"));
  ASSERT_TRUE(vbp);
  const HandPalette pal = hand_palette();
  for (int i = 0; i < 256; ++i) ASSERT_EQ(data()->palette.rgb[i], pal.rgb[i]) << i;
  // (faction slot, level, colour) and k = system.txt value + 10 (engine-units §2.1).
  const int faction_k[8] = {105, 152, 4, 72, 251, 80, 229, 237};
  const int probes[][3] = {{1, 12, 100}, {1, 0, 10}, {2, 23, 200}, {3, 6, 64}, {4, 17, 150}, {7, 9, 33}, {0, 20, 180}};
  for (const auto& p : probes) {
    const int at = p[1] * 256 + p[2];
    const uint8_t base = vbp->shade[at];
    EXPECT_EQ(data()->colours.faction[p[0]][at], hand_tint(pal, base, static_cast<uint8_t>(faction_k[p[0]])))
        << "slot " << p[0] << " L " << p[1] << " c " << p[2];
  }
  const int armour_k[4] = {105, 243, 98, 80};
  for (int a = 0; a < 4; ++a) {
    const int at = (5 + 4 * a) * 256 + 120 + a;
    EXPECT_EQ(data()->colours.armour[a][at], hand_tint(pal, vbp->shade[at], static_cast<uint8_t>(armour_k[a]))) << a;
  }
  // engine-details §7: VBP's shade of colour 245 is index 0, which every tint keeps at 0.
  for (int l = 0; l < 24; ++l) {
    EXPECT_EQ(vbp->shade[l * 256 + 245], 0) << l;
    EXPECT_EQ(data()->colours.faction[1][l * 256 + 245], 0) << l;
  }
}

TEST(UnitColours, LevelAndSheathTables) {
  NEED_DATA();
  const auto& c = data()->colours;
  for (int l = 0; l < 24; ++l) EXPECT_EQ(c.level[l * 256 + 77], l);
  const HandPalette pal = hand_palette();
  // engine-units §2.3: level 0 blends 30 % toward colour 72, level 23 59 % (p = (1*30 + 23*60)/24).
  const int d = 130;
  for (const auto& [l, p] : {std::pair{0, 30}, std::pair{23, 58}, std::pair{12, 45}}) {
    units::Rgb want{};
    for (int ch = 0; ch < 3; ++ch) want[ch] = static_cast<uint8_t>((pal.rgb[d][ch] * (100 - p) + pal.rgb[72][ch] * p) / 100);
    EXPECT_EQ(c.sheath[l * 256 + d], data()->palette.nearest(want)) << l;
  }
  EXPECT_EQ(c.sheath[5 * 256 + 3], 3);      // outside 10..245: unchanged (INFERRED)
  EXPECT_EQ(c.sheath[5 * 256 + 250], 250);
}

// ---- offsets from the A*.cvr files ----

TEST(UnitOffsets, DeltasOfTheAnimationFiles) {
  NEED_DATA();
  const std::pair<const char*, core::Vec3f units::AnimOffsets::*> files[] = {
      {"AVGMTGUN.cvr", &units::AnimOffsets::gun},
      {"ADROPER.cvr", &units::AnimOffsets::drop},
      {"AVHT-GunReposition.cvr", &units::AnimOffsets::ht_gun},
      {"AVHT-LightsReposition.cvr", &units::AnimOffsets::ht_lights}};
  for (const auto& [file, member] : files) {
    auto m = core::load_cvr(test::find_ci(test::smac_dir(), file));
    ASSERT_TRUE(m) << file;
    core::Vec3f want{};
    if (m->frames == 2)  // engine-details §5.1: only a 2-frame file gives an offset
      for (int i = 0; i < 3; ++i) want[i] = m->objects[0].anim.location[1][i] - m->objects[0].anim.location[0][i];
    EXPECT_EQ(data()->offsets.*member, want) << file;
    std::printf("%s: %u frames, delta (%g, %g, %g)\n", file, m->frames, want[0], want[1], want[2]);
  }
  const units::Unit inf = build(spec(0, 1, 1, 1));
  EXPECT_EQ(inf.parts[0].offset, units::kInfantryOffset);
  EXPECT_EQ(inf.parts[1].offset, data()->offsets.gun);
  EXPECT_EQ(build(spec(1, 14, 0, 1)).parts[9].offset, data()->offsets.drop);
  const units::Unit ht = build(spec(2, 1, 0, 1));
  EXPECT_EQ(ht.parts[6].offset, data()->offsets.ht_lights);
  EXPECT_EQ(ht.parts[7].offset, data()->offsets.ht_gun);
}

// ---- every unit whose files are present renders ----

TEST(UnitAssets, EveryUnitWithItsFilesRendersInAllFacings) {
  NEED_DATA();
  units::ModelCache cache;
  units::CatalogueFilter f;
  f.natives = true;
  f.reactors = {1};  // the reactor swaps one file (VRCP0r, VR0r): one of them keeps this test quick
  std::map<std::string, int> missing;
  int drawn = 0, lacking = 0;
  render::PreparedView scratch;
  render::Frame frame;
  const auto catalogue = units::unit_catalogue(data()->components, f);
  for (size_t i = 0; i < catalogue.size(); ++i) {
    if (!test::in_sample(i)) continue;  // 1 in CVRSPLAT_TEST_SAMPLE under the sanitizers
    const auto& s = catalogue[i];
    auto u = units::build_unit(data()->components, s, data()->offsets);
    ASSERT_TRUE(u);
    auto scene = units::unit_scene(*data(), u.value(), cache);
    const auto lack = units::missing_files(*data(), u.value());
    if (!lack.empty()) {
      ASSERT_FALSE(scene);
      EXPECT_EQ(scene.error().kind, core::ErrorKind::not_found);
      EXPECT_NE(scene.error().message.find(u->name), std::string::npos);
      EXPECT_NE(scene.error().message.find(lack[0]), std::string::npos);
      for (const auto& m : lack) ++missing[m];
      ++lacking;
      continue;
    }
    ASSERT_TRUE(scene) << scene.error().to_string();
    for (const auto& p : scene->parts) EXPECT_EQ(p.table == nullptr, p.part.table == PartTable::kOwn);
    for (int facing = 0; facing < 8; ++facing) {
      render::ViewSpec v = u->view(0);
      v.facing = facing, v.canvas = render::Canvas{300, 240, 150, 160};  // larger than any unit at zoom 0
      render::render_view(scene->scene, v, scratch, frame, render::kOutIndex);
      EXPECT_GT(frame.clip.voxels, 0u) << u->name;
      EXPECT_EQ(frame.clip.clipped, 0u) << u->name;
    }
    ++drawn;
  }
  std::string lacks;
  for (const auto& [file, n] : missing) lacks += " " + file + " (" + std::to_string(n) + ")";
  std::printf("catalogue (Fission, 1 in %d): %d units drawn in 8 facings; %d skipped, missing:%s\n",
              test::sample_stride(), drawn, lacking, lacks.c_str());
  EXPECT_GT(drawn, 0);
}

}  // namespace
}  // namespace cvrsplat
