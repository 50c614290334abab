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
  kArmourClass0,     // armour 0 or 9: the chassis's class-0 files (§5.2)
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

// How the file name ends: "VRCP0" + (r-1).
enum class Digit : uint8_t { kNone, kReactorMinus1 };

struct PartRule {
  const char* file;
  When when = When::kAlways;
  PartTable table = PartTable::kOwn;
  PartOffset offset = PartOffset::kNone;
  FrameRule frame = FrameRule::kZero;
  Digit digit = Digit::kNone;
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

// What the armour builder adds besides its own model (engine-refs
// shipped-light/units-matrix README, "Armour files the builder adds",
// observed over every chassis × armour by running the game's builder).
enum class ArmourParts : uint8_t {
  kNone,     // armour 0: nothing (the chassis builder added the …00 files)
  kClass1,   // 1, 2, 3, 6, 7: the chassis's …01 files (vipta00 on infantry)
  kSpecial,  // 4, 8, 9: after the model, the chassis's special …00 files, own palette
  kSheath,   // 5, first pass: the sheath files (vhta00 vhtta00 on the hovertank only)
};

struct ArmourRow {
  int id;
  const char* cite;
  bool class0;                   // the chassis builder adds its …00 files (armours 0 and 9)
  ArmourParts parts;
  bool has_table;                // 2, 3, 6, 7 draw the armour builder's parts with a tint table
  ArmourTint tint;
  std::vector<PartRule> special; // Photon, Stasis, Psi models (§5.4)
};
// §5.4, 0x4cad10 (jump table 0x4cb358): by armour id.
const std::vector<ArmourRow>& armour_table();

// The armour builder's chassis files (jump table 0x4cb380) by ArmourParts,
// plus the Probability Sheath's overlay pass (armour builder argument 1).
struct ArmourChassisRow {
  int chassis;
  const char* cite;
  std::vector<PartRule> class1, special, sheath, overlay;
};
// By chassis id; the missile (8) has no row: it takes no armour parts.
const std::vector<ArmourChassisRow>& armour_chassis_table();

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
