#include "units/unit_tables.h"

#include "units/components.h"

namespace cvrsplat::units {
namespace {
using W = When;
using T = PartTable;
using O = PartOffset;
using F = FrameRule;
using D = Digit;
}  // namespace

const std::vector<RuleRow>& chassis_table() {
  static const std::vector<RuleRow> kRows = {
      {kInfantry, "§5.2 Infantry (0x4ca310, jump table 0x4ca9b7)",
       {{"VI.cvr", W::kInfantryCombat, T::kOwn, O::kInfantry, F::kCounterMod15},
        {"vpt.cvr", W::kInfantryProbe, T::kOwn, O::kInfantry, F::kCounterMod15},
        {"VB.cvr", W::kInfantryOther},
        {"VBP.cvr", W::kInfantryOther, T::kFaction},
        {"VCL.cvr", W::kInfantryOther},
        {"VCLT00.cvr", W::kInfantryOther},
        {"VLIGHTS.cvr", W::kInfantryOther}}},
      {kSpeeder, "§5.2 Speeder",
       {{"VRCP0", W::kReactor, T::kOwn, O::kNone, F::kZero, D::kReactorMinus1},
        {"VGMC.cvr"},
        {"VGMCP.cvr", W::kAlways, T::kFaction},
        {"VB.cvr"},
        {"VBP.cvr", W::kAlways, T::kFaction},
        {"VSP.cvr"},
        {"vsptb.cvr", W::kAlways, T::kOwn, O::kNone, F::kCounter},
        {"vsptf.cvr", W::kAlways, T::kOwn, O::kNone, F::kCounter},
        {"VLIGHTS.cvr"}}},
      {kHovertank, "§5.2 Hovertank",
       {{"VB.cvr"},
        {"vht-vbp.cvr", W::kAlways, T::kFaction},
        {"vhtp.cvr", W::kAlways, T::kFaction},
        {"vhttp.cvr", W::kAlways, T::kFaction},
        {"vhta00.cvr", W::kArmourClass0},
        {"vhtta00.cvr", W::kArmourClass0},
        {"VLIGHTS.cvr", W::kAlways, T::kOwn, O::kHtLights}}},
      {kFoil, "§5.2 Foil",
       {{"VRCP0", W::kReactor, T::kOwn, O::kNone, F::kZero, D::kReactorMinus1},
        {"VGMC.cvr"},
        {"VGMCP.cvr", W::kAlways, T::kFaction},
        {"VB.cvr"},
        {"VBP.cvr", W::kAlways, T::kFaction},
        {"VFL.cvr"}}},
      {kCruiser, "§5.2 Cruiser",
       {{"VB.cvr"},
        {"VBP.cvr", W::kAlways, T::kFaction},
        {"VGMC.cvr"},
        {"VGMCP.cvr", W::kAlways, T::kFaction},
        {"VCU.cvr"},
        {"VCUP.cvr", W::kAlways, T::kFaction},
        {"VCUW.cvr"},
        {"VCUA00.cvr", W::kArmourClass0}}},
      {kNeedlejet, "§5.2 Needlejet",
       {{"VRCP0", W::kReactor, T::kOwn, O::kNone, F::kZero, D::kReactorMinus1},
        {"VB.cvr"},
        {"VBP.cvr", W::kAlways, T::kFaction},
        {"VGMC.cvr"},
        {"VGMCP.cvr", W::kAlways, T::kFaction},
        {"VJTP.cvr", W::kAlways, T::kFaction},
        {"VJT00.cvr", W::kArmourClass0}}},
      {kCopter, "§5.2 Copter",
       {{"VRCP0", W::kReactor, T::kOwn, O::kNone, F::kZero, D::kReactorMinus1},
        {"VB.cvr"},
        {"VBP.cvr", W::kAlways, T::kFaction},
        {"VGMC.cvr"},
        {"VGMCP.cvr", W::kAlways, T::kFaction},
        {"vct.cvr"},
        {"VCTP.cvr", W::kAlways, T::kFaction},
        {"VCTB.cvr", W::kAlways, T::kOwn, O::kNone, F::kCounterMod15},
        {"vct00.cvr", W::kArmourClass0, T::kFaction}}},
      {kGravship, "§5.2 Gravship",
       {{"VRCP0", W::kReactor, T::kOwn, O::kNone, F::kZero, D::kReactorMinus1},
        {"VB.cvr"},
        {"VBP.cvr", W::kAlways, T::kFaction},
        {"VGMC.cvr"},
        {"VGMCP.cvr", W::kAlways, T::kFaction},
        {"VGS.cvr"},
        {"VGSP.cvr", W::kAlways, T::kFaction}}},
      {kMissile, "§5.2 Missile",
       {{"vw13.cvr", W::kPlanetBuster},
        {"VM.cvr", W::kNotPlanetBuster},
        {"VB.cvr"},
        {"VBP.cvr", W::kAlways, T::kFaction}}},
  };
  return kRows;
}

const std::vector<RuleRow>& weapon_mode_table() {
  static const std::vector<RuleRow> kRows = {
      {kModeTransport, "§5.3 mode 7 Transport", {{"VWNTT.cvr"}}},
      {kModeColony, "§5.3 mode 8 Colony",
       {{"drop.cvr", W::kChassis0},
        {"droplet.cvr", W::kChassis0},
        {"droplet.cvr", W::kNotChassis0, T::kOwn, O::kDrop}}},
      {kModeFormer, "§5.3 mode 9 Former", {{"vt.cvr", W::kChassis0}, {"vwntu.cvr"}}},
      {kModeSupply, "§5.3 mode 10 Supply", {{"VWNST.cvr"}}},
      {kModeProbe, "§5.3 mode 11 Probe", {{"ptmod.cvr", W::kNotChassis0}}},
      {kModeArtifact, "§5.3 mode 12 Artifact", {{"VWNAA.cvr"}}},
  };
  return kRows;
}

int combat_weapon_model(int offence) {
  // §5.3: offence -1 (Psi) -> 11 (VW12); else this table at clamp(o, 0, 24).
  static constexpr int kByOffence[25] = {-1, -1, 0, 0, 1, 3, 2, 2, 4, 4, 5, 5, 6,
                                         7,  7,  7, 8, 8, 8, 8, 9, 9, 9, 9, 10};
  if (offence == -1) return 11;
  return kByOffence[offence < 0 ? 0 : offence > 24 ? 24 : offence];
}

PartOffset combat_weapon_offset(int chassis) {
  // §5.3: infantry uses Δgun, hovertank ΔhtGun, the others no offset.
  if (chassis == kInfantry) return PartOffset::kGun;
  if (chassis == kHovertank) return PartOffset::kHtGun;
  return PartOffset::kNone;
}

const std::vector<ArmourRow>& armour_table() {
  using A = ArmourTint;
  using P = ArmourParts;
  // Which armour gets which files is the units-matrix README's observed table
  // (the game's builder run over every chassis × armour); no armour reaches
  // a class-2 file (VSPA02, vipta01, VCT02).
  static const std::vector<ArmourRow> kRows = {
      {0, "§5.4 armour 0 None: class 0", true, P::kNone, false, A::kPlasma, {}},
      {1, "§5.4 armour 1 Synthmetal: class 1, own palette", false, P::kClass1, false, A::kPlasma, {}},
      {2, "§5.4 armour 2 Plasma: class 1, table 0x78ca2c", false, P::kClass1, true, A::kPlasma, {}},
      {3, "§5.4 armour 3 Silksteel: class 1, table 0x78e22c", false, P::kClass1, true, A::kSilksteel, {}},
      {4, "§5.4 armour 4 Photon Wall: own models, special", false, P::kSpecial, false, A::kPlasma,
       {{"viptawal.cvr", W::kCombatOrProbe, T::kOwn, O::kInfantry, F::kCounter},
        {"a.cvr", W::kNotCombatOrProbe},
        {"apwall.cvr", W::kNotCombatOrProbe}}},
      {5, "§5.4 armour 5 Probability Sheath: sheath files (0x782008 in the overlay pass)", false, P::kSheath, false,
       A::kPlasma, {}},
      {6, "§5.4 armour 6 Neutronium: class 1, table 0x78fa2c", false, P::kClass1, true, A::kNeutronium, {}},
      {7, "§5.4 armour 7 Antimatter: class 1, table 0x79122c", false, P::kClass1, true, A::kAntimatter, {}},
      {8, "§5.4 armour 8 Stasis: own models, special", false, P::kSpecial, false, A::kPlasma,
       {{"viptasgn.cvr", W::kCombatOrProbe, T::kOwn, O::kInfantry, F::kCounter},
        {"a.cvr", W::kNotCombatOrProbe},
        {"asgen.cvr", W::kNotCombatOrProbe}}},
      {9, "§5.4 armour 9 Psi: own models, special and class 0", true, P::kSpecial, false, A::kPlasma,
       {{"viptapsi.cvr", W::kCombatOrProbe, T::kOwn, O::kInfantry, F::kCounter},
        {"a.cvr", W::kNotCombatOrProbe},
        {"apsid.cvr", W::kNotCombatOrProbe}}},
  };
  return kRows;
}

const std::vector<ArmourChassisRow>& armour_chassis_table() {
  // class1 / special / sheath: observed (units-matrix README). overlay: the
  // Probability Sheath's second pass, not observed (the emulator ran only
  // the first); INFERRED from §5.4 as documented in docs/units.md.
  static const PartRule kVA01{"VA01.cvr"};
  static const std::vector<ArmourChassisRow> kRows = {
      {kInfantry, "§5.4 infantry (0x4cb380)",
       {{"vipta00.cvr", W::kCombatOrProbe, T::kOwn, O::kInfantry, F::kCounterMod15}, {"VA01.cvr", W::kNotCombatOrProbe}},
       {},
       {},
       {{"vipta00.cvr", W::kCombatOrProbe, T::kOwn, O::kInfantry, F::kCounterMod15}, {"VA01.cvr", W::kNotCombatOrProbe}}},
      {kSpeeder, "§5.4 speeder", {kVA01, {"VSPA01.cvr"}}, {}, {}, {kVA01, {"VSPA01.cvr"}}},
      {kHovertank, "§5.4 hovertank", {{"vhta01.cvr"}, {"vhtta01.cvr"}}, {{"vhta00.cvr"}, {"vhtta00.cvr"}},
       {{"vhta00.cvr"}, {"vhtta00.cvr"}}, {{"vhta00.cvr"}, {"vhtta00.cvr"}}},
      {kFoil, "§5.4 foil", {kVA01}, {}, {}, {kVA01}},
      {kCruiser, "§5.4 cruiser", {{"VCUA01.cvr"}}, {{"VCUA00.cvr"}}, {}, {{"VCUA00.cvr"}}},
      {kNeedlejet, "§5.4 needlejet", {kVA01, {"VJT01.cvr"}}, {{"VJT00.cvr"}}, {}, {kVA01, {"VJT01.cvr"}}},
      {kCopter, "§5.4 copter", {{"vct01.cvr"}, kVA01}, {{"vct00.cvr"}, kVA01}, {}, {{"vct00.cvr"}, kVA01}},
      {kGravship, "§5.4 gravship", {kVA01}, {}, {}, {kVA01}},
  };
  return kRows;
}

const std::vector<RuleRow>& reactor_table() {
  static const std::vector<RuleRow> kRows = {
      {0, "§5.5 reactor (0x4cb3b0)",
       {{"viptr0", W::kCombatOrProbe, T::kOwn, O::kInfantry, F::kZero, D::kReactorMinus1},
        {"vpbr0", W::kMissile, T::kOwn, O::kNone, F::kZero, D::kReactorMinus1},
        {"VR0", W::kAlways, T::kOwn, O::kNone, F::kZero, D::kReactorMinus1}}},
      {15, "§5.5 Heavy Artillery (abil & 0x8000)", {{"VHR.cvr"}}},
  };
  return kRows;
}

const std::vector<RuleRow>& ability_table() {
  // §5.6, in the code's order; the test for 0x1 appears twice, so ssf is added twice.
  static const std::vector<RuleRow> kRows = {
      {0, "§5.6 0x1 Super Former", {{"ssf.cvr"}, {"ssf.cvr"}}},
      {5, "§5.6 0x20 Air Superiority", {{"sas.cvr"}}},
      {7, "§5.6 0x80 Carrier Deck", {{"scd.cvr"}}},
      {9, "§5.6 0x200 Comm Jammer", {{"scj.cvr"}}},
      {10, "§5.6 0x400 Antigrav Struts", {{"sags.cvr"}}},
      {13, "§5.6 0x2000 Fungicide Tanks", {{"sft.cvr"}}},
      {15, "§5.6 0x8000 Heavy Artillery", {{"vhr.cvr"}}},
      {18, "§5.6 0x40000 Hypnotic Trance", {{"sht.cvr"}}},
      {21, "§5.6 0x200000 Repair Bay", {{"srb.cvr"}}},
      {4, "§5.6 0x10 Drop Pods", {{"sdp.cvr"}}},
  };
  return kRows;
}

ScaleTweak scale_tweak(int chassis, int weapon) {
  // engine-units §2.4 (0x4c9de0, [0x677db8] = 10.0, [0x677db4] = 8.0), by weapon index.
  if (chassis == kInfantry && (weapon < 3 || weapon == kProbeTeam)) return {10, 8, "§2.4 infantry, weapon < 3 or Probe"};
  if (chassis == kInfantry) return {8, 10, "§2.4 infantry, other weapons"};
  if (chassis == kSpeeder && weapon == kProbeTeam) return {10, 8, "§2.4 speeder, Probe"};
  return {1, 1, "§2.4 other"};
}

}  // namespace cvrsplat::units
