// cvrsplat::units — the vehicle builder's rules as data, one table per
// component kind (engine-details §5, engine-units §2.4–2.6). Each row cites
// the section and address it comes from; unit_builder walks them in the
// game's order: chassis, weapon, armour, reactor, abilities (0x4ca250).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "units/unit_parts.h"

namespace cvrsplat::units {

// When a rule row applies.
enum class When : uint8_t {
  kAlways,
  kReactor,          // reactor != 0 (VRCP(r), §5.1)
  kArmourClass0,     // armour class 0 (§5.2)
  kInfantryCombat,   // chassis 0 with a combat weapon (mode < 3)
  kInfantryProbe,    // chassis 0 with the Probe Team (w = 18)
  kInfantryOther,    // chassis 0, any other weapon except the Alien Artifact (w = 19)
  kPlanetBuster,     // w = 13
  kNotPlanetBuster,
  kChassis0,
  kNotChassis0,
  kCombatOrProbe,    // chassis 0 with a combat weapon or the Probe Team (§5.4, §5.5)
  kNotCombatOrProbe,
  kMissile,          // chassis 8
};

// How the file name ends: "VRCP0" + (r-1), "VSPA0" + class, "vipta0" + (class-1).
enum class Digit : uint8_t { kNone, kReactorMinus1, kClass, kClassMinus1 };

struct PartRule {
  const char* file;
  When when = When::kAlways;
  PartTable table = PartTable::kOwn;
  PartOffset offset = PartOffset::kNone;
  FrameRule frame = FrameRule::kZero;
  Digit digit = Digit::kNone;
  const char* special_file = nullptr;  // armour parts: the file used when the armour has a table
  bool sheath_keeps_file = false;      // ... except for armour 5 (needlejet VJT01, §5.4)
};

struct RuleRow {
  int id;             // chassis, weapon mode, armour or ability bit, by table
  const char* cite;   // section and address
  std::vector<PartRule> parts;
};

// §5.2, 0x4ca310: parts by chassis id.
const std::vector<RuleRow>& chassis_table();
// §5.3, 0x4ca9e0: non-combat weapon parts by weapon mode (7..12).
const std::vector<RuleRow>& weapon_mode_table();
// §5.3: combat weapon model index from offence (VW{idx+1:02}; -1 = no model).
int combat_weapon_model(int offence);
// §5.3: attachment offset of the combat weapon model by chassis.
PartOffset combat_weapon_offset(int chassis);

struct ArmourRow {
  int id;
  const char* cite;
  int armour_class;              // §5.2: 0 for 0 and 9, 2 for 4 and 8, else 1
  bool has_table;                // 2, 3, 6, 7 use a tint table (§5.4)
  ArmourTint tint;
  std::vector<PartRule> special; // Photon, Stasis, Psi models (§5.4)
};
// §5.4, 0x4cad10 (jump table 0x4cb358): by armour id.
const std::vector<ArmourRow>& armour_table();
// §5.4 (jump table 0x4cb380): class parts by chassis id, when the class is not 0.
const std::vector<RuleRow>& armour_chassis_table();
// §5.5, 0x4cb3b0, applies when r != 0: row 0 holds alternatives (the first
// part whose condition holds is added), row 1 (id = ability bit 15, Heavy
// Artillery) is added when the unit has that ability.
const std::vector<RuleRow>& reactor_table();
// §5.6, 0x4ca110: ability parts by ability mask bit, in the code's order.
const std::vector<RuleRow>& ability_table();

// engine-units §2.4: the unit scale tweak as num/den from the prototype's chassis and weapon.
struct ScaleTweak { int num, den; const char* cite; };
ScaleTweak scale_tweak(int chassis, int weapon);

}  // namespace cvrsplat::units
