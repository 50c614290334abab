// cvrsplat::units — the game's vehicle builder (0x4c9de0, engine-details §5):
// a unit design -> the ordered list of parts it draws, and its scale.
//
// build_unit walks the rule tables of unit_tables.h in the game's order
// (chassis, weapon, armour, reactor, abilities), applying the Probe Team rule
// (§5.1, engine-units §2.6), the natives (prototypes 8-10, engine-units §2.5)
// and the scale tweaks (engine-units §2.4). It checks ids against the lists
// of Components and returns an Error for an id out of range or a negative
// counter; it does not judge whether the game lets a player design the unit
// (see unit_catalogue.h). Pure function of its inputs; no file access.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "units/components.h"
#include "units/unit_parts.h"
#include "render/view.h"

namespace cvrsplat::units {

inline constexpr int kNativeMindWorms = 8, kNativeIsle = 9, kNativeLocusts = 10;  // prototype ids

struct UnitSpec {
  int chassis = kInfantry, weapon = 0, armour = 0;
  int reactor = 1;          // prototype byte: 0 none, 1 Fission .. 4 Singularity
  uint32_t abilities = 0;   // bit n = #ABILITIES row n
  int faction = 1;          // slot 0..7 (the player number; clamped as VEH+0xE is)
  int counter = 0;          // the global animation counter [0x8cc510]
  int native = 0;           // 0, or prototype 8 Mind Worms, 9 Isle, 10 Locusts
  int native_level = -1;    // engine-units §2.5 level; -1 = the zeroed game state's value
};

struct Unit {
  UnitSpec spec;                    // natives: chassis/weapon/armour from #UNITS rows 8-10
  int built_chassis = 0;            // chassis after the Probe Team rule
  std::vector<UnitPart> parts;      // first pass, in add order
  std::vector<UnitPart> overlay;    // armour 5 only: the overlay pass (see build_unit)
  int scale_num = 1, scale_den = 1; // times the vehicle scale (render::ViewSpec::scale_num/den)
  std::vector<std::string> scale_rules;
  std::string name;                 // "Speeder-Laser-Synthmetal_Armor-Fusion_Reactor-slot1"

  // The view of the unit at ZOOM: the game's scale times scale_num/scale_den.
  render::ViewSpec view(int zoom) const;
  // Its pixels per scene unit, float32 as the game stores it (render::view_scale).
  float unit_scale(int zoom) const;
};

// The overlay of the Probability Sheath (armour 5, engine-details §3.4): the
// game draws a second pass with render_multi_table_dest(…, 24, 0x6f04f4) that
// remaps destination pixels through UnitColours::sheath by level. INFERRED:
// that pass holds only the armour builder's parts, called with table 0x782008
// (PartTable::kLevel), so `overlay` lists exactly those.
core::Result<Unit> build_unit(const Components& comp, const UnitSpec& spec, const AnimOffsets& offsets);

// The file-name-safe unit name build_unit gives.
std::string unit_name(const Components& comp, const UnitSpec& spec);

}  // namespace cvrsplat::units
