// cvrsplat::units — what a unit is made of: the ordered parts the game's
// vehicle builder adds (engine-details §5), before anything is drawn.
//
// A UnitPart names a .cvr file (spelled as engine-details §5 spells it; look
// it up case-insensitively), the colour table it is drawn with, its offset
// (added to every frame's location) and the frame passed to add_object (the
// renderer takes frame % the file's frame count, engine-details §3.2). The
// add_object variant follows from table and offset (engine-details §3.2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model.h"
#include "units/colour_tables.h"

namespace cvrsplat::units {

// Colour table of a part (engine-details §3.1–3.2).
enum class PartTable : uint8_t {
  kOwn,      // the file's own PALETTE_DATA shade table
  kFaction,  // T_f of the unit's faction slot (the "paint" parts)
  kArmour,   // UnitColours::armour[tint] (armour 2, 3, 6, 7)
  kLevel,    // UnitColours::level (Probability Sheath overlay pass)
};

// Where a part's offset comes from (engine-details §5.1).
enum class PartOffset : uint8_t {
  kNone,
  kInfantry,  // O_I = (-400, 200, 0), 0x68b9d0
  kGun,       // Δ of AVGMTGUN
  kDrop,      // Δ of ADROPER
  kHtGun,     // Δ of AVHT-GunReposition
  kHtLights,  // Δ of AVHT-LightsReposition
};

// The four add_object entry points (engine-details §3.2).
enum class AddVariant : uint8_t {
  kAddObject,             // 0x616312 (data, frame)
  kAddObjectOffset,       // 0x615c8a (data, off, frame)
  kAddObjectTable,        // 0x6164af (data, table, frame)
  kAddObjectTableOffset,  // 0x615e2b (data, table, off, frame)
};
const char* variant_name(AddVariant v);  // "add_object", "add_object_offset", ...

// How a part's frame follows the animation counter cnt (§5.1–5.2, engine-units §2.5).
enum class FrameRule : uint8_t {
  kZero,          // 0
  kCounter,       // cnt (vsptb, vsptf, viptawal…, nlc)
  kCounterMod15,  // cnt % 15 (VI, vpt, vipta0x, VCTB)
  kNative,        // 30 + cnt % 5 (nw, ni)
};

// The sub-builder of 0x4c9de0 that adds a part (engine-details §5): chassis
// 0x4ca310, weapon 0x4ca9e0, armour 0x4cad10, reactor 0x4cb3b0, abilities 0x4ca110.
enum class SubBuilder : uint8_t { kChassis, kWeapon, kArmour, kReactor, kAbility };
const char* builder_name(SubBuilder b);  // "chassis", "weapon", "armour", "reactor", "ability"

struct UnitPart {
  std::string file;
  PartTable table = PartTable::kOwn;
  ArmourTint tint = ArmourTint::kPlasma;  // when table == kArmour
  PartOffset offset_from = PartOffset::kNone;
  core::Vec3f offset{};                    // resolved from offset_from
  int frame = 0;
  FrameRule frame_rule = FrameRule::kZero;
  std::string rule;                        // the table row that added it, e.g. "§5.2 Speeder"
  SubBuilder builder = SubBuilder::kChassis;

  AddVariant variant() const;
};

// The Δ offsets of the four animation files (engine-details §5.1): obj0's
// location at frame 1 minus frame 0 when the file has exactly 2 frames, else 0.
struct AnimOffsets {
  core::Vec3f gun{}, drop{}, ht_gun{}, ht_lights{};
};
inline constexpr core::Vec3f kInfantryOffset{-400.f, 200.f, 0.f};  // O_I, 0x68b9d0
// Δ of one animation file's model (engine-details §5.1, 0x456063).
core::Vec3f anim_delta(const core::Model& m);

}  // namespace cvrsplat::units
