#include "units/unit_builder.h"

#include <algorithm>

#include "core/text.h"
#include "units/unit_tables.h"

namespace cvrsplat::units {
namespace {

struct Ctx {
  int chassis, weapon, mode, armour;
  bool class0;  // armour 0 or 9 (ArmourRow::class0)
  int reactor, counter;
  int faction;
  bool combat() const { return mode < 3; }
  bool combat_or_probe() const { return chassis == kInfantry && (combat() || weapon == kProbeTeam); }
};

bool holds(When w, const Ctx& c) {
  switch (w) {
    case When::kAlways: return true;
    case When::kReactor: return c.reactor != 0;
    case When::kArmourClass0: return c.class0;
    case When::kInfantryCombat: return c.chassis == kInfantry && c.combat();
    case When::kInfantryProbe: return c.chassis == kInfantry && c.weapon == kProbeTeam;
    case When::kInfantryOther:
      return c.chassis == kInfantry && !c.combat() && c.weapon != kProbeTeam && c.weapon != kAlienArtifact;
    case When::kPlanetBuster: return c.weapon == kPlanetBuster;
    case When::kNotPlanetBuster: return c.weapon != kPlanetBuster;
    case When::kChassis0: return c.chassis == kInfantry;
    case When::kNotChassis0: return c.chassis != kInfantry;
    case When::kCombatOrProbe: return c.combat_or_probe();
    case When::kNotCombatOrProbe: return !c.combat_or_probe();
    case When::kMissile: return c.chassis == kMissile;
  }
  return false;
}

core::Vec3f offset_of(PartOffset o, const AnimOffsets& a) {
  switch (o) {
    case PartOffset::kNone: return {};
    case PartOffset::kInfantry: return kInfantryOffset;
    case PartOffset::kGun: return a.gun;
    case PartOffset::kDrop: return a.drop;
    case PartOffset::kHtGun: return a.ht_gun;
    case PartOffset::kHtLights: return a.ht_lights;
  }
  return {};
}

struct Builder {
  const Ctx& c;
  const AnimOffsets& offsets;
  std::vector<UnitPart>& out;

  SubBuilder by;  // the sub-builder whose parts are being added

  // armour_table: the armour pass's table (kOwn = none), which the armour
  // builder's chassis files take (§5.4).
  void add(const PartRule& r, const std::string& cite, PartTable armour_table = PartTable::kOwn,
           ArmourTint tint = ArmourTint::kPlasma) {
    if (!holds(r.when, c)) return;
    UnitPart p;
    p.file = r.file;
    if (r.digit == Digit::kReactorMinus1) p.file += std::to_string(c.reactor - 1) + ".cvr";
    p.table = armour_table != PartTable::kOwn ? armour_table : r.table;
    p.tint = tint;
    p.offset_from = r.offset;
    p.offset = offset_of(r.offset, offsets);
    p.frame = r.frame == FrameRule::kCounter ? c.counter : r.frame == FrameRule::kCounterMod15 ? c.counter % 15 : 0;
    p.frame_rule = r.frame;
    p.rule = cite;
    p.builder = by;
    out.push_back(std::move(p));
  }
  void add_all(const RuleRow& row) {
    for (const auto& r : row.parts) add(r, row.cite);
  }
};

const RuleRow* row_for(const std::vector<RuleRow>& rows, int id) {
  for (const auto& r : rows)
    if (r.id == id) return &r;
  return nullptr;
}

// §5.3, 0x4ca9e0.
void add_weapon(Builder& b, const Components& comp) {
  const Ctx& c = b.c;
  if (c.chassis == kMissile) return;  // the missile chassis added its payload
  if (c.weapon == kPlanetBuster) return b.add({"vw13.cvr"}, "§5.3 w = 13");
  if (c.weapon == kConventionalPayload) return b.add({"VM.cvr"}, "§5.3 w = 20");
  if (c.combat()) {
    const int idx = combat_weapon_model(comp.alpha.weapons[static_cast<size_t>(c.weapon)].offence);
    if (idx < 0) return;  // no model (Hand Weapons); INFERRED: no gun mount either
    const std::string file = (idx + 1 < 10 ? "VW0" : "VW") + std::to_string(idx + 1) + ".cvr";
    PartRule gun{file.c_str()};
    gun.offset = combat_weapon_offset(c.chassis);
    b.add(gun, "§5.3 combat weapon VW{idx+1}");
    if (c.chassis == kInfantry) {
      b.add({"VGMT.cvr"}, "§5.3 infantry gun mount");
      b.add({"VGMTP.cvr", When::kAlways, PartTable::kFaction}, "§5.3 infantry gun mount");
    }
    return;
  }
  if (const RuleRow* row = row_for(weapon_mode_table(), c.mode)) b.add_all(*row);
}

const ArmourChassisRow* armour_row_for(int chassis) {
  for (const auto& r : armour_chassis_table())
    if (r.chassis == chassis) return &r;
  return nullptr;
}

// §5.4, 0x4cad10, first pass: the armour's own model, then the chassis's
// files for the armour's kind (units-matrix README table).
void add_armour(Builder& b, const ArmourRow& arm) {
  b.by = SubBuilder::kArmour;
  for (const auto& r : arm.special) b.add(r, arm.cite);
  const ArmourChassisRow* row = armour_row_for(b.c.chassis);
  if (!row) return;
  const std::vector<PartRule>& files = arm.parts == ArmourParts::kClass1    ? row->class1
                                       : arm.parts == ArmourParts::kSpecial ? row->special
                                       : arm.parts == ArmourParts::kSheath  ? row->sheath
                                                                            : std::vector<PartRule>{};
  const PartTable table = arm.has_table ? PartTable::kArmour : PartTable::kOwn;
  for (const auto& r : files) b.add(r, row->cite, table, arm.tint);
}

// The Probability Sheath's overlay pass (armour builder argument 1), drawn
// with the level table 0x782008 (see the header).
void add_sheath_overlay(Builder& b) {
  b.by = SubBuilder::kArmour;
  if (const ArmourChassisRow* row = armour_row_for(b.c.chassis))
    for (const auto& r : row->overlay) b.add(r, row->cite, PartTable::kLevel);
}

// §5.5, 0x4cb3b0.
void add_reactor(Builder& b, uint32_t abilities) {
  if (b.c.reactor == 0) return;
  const auto& rows = reactor_table();
  for (const auto& r : rows[0].parts)
    if (holds(r.when, b.c)) {
      b.add(r, rows[0].cite);
      break;
    }
  if (abilities & (1u << rows[1].id)) b.add_all(rows[1]);
}

std::string safe(std::string s) {
  std::replace(s.begin(), s.end(), ' ', '_');
  s.erase(std::remove_if(s.begin(), s.end(), [](char ch) { return ch == '\'' || ch == '/' || ch == '\\'; }), s.end());
  // alpha.txt may be Latin-1: the name becomes file names and JSON, which must agree.
  return core::valid_utf8(s);
}

}  // namespace

render::ViewSpec Unit::view(int zoom) const {
  render::ViewSpec v;
  v.zoom = zoom;
  v.scale_num = scale_num, v.scale_den = scale_den;
  return v;
}

float Unit::unit_scale(int zoom) const { return render::view_scale(view(zoom)); }

std::string unit_name(const Components& comp, const UnitSpec& s) {
  const std::string slot = "-slot" + std::to_string(std::clamp(s.faction, 0, 7));
  if (s.native) {
    const size_t row = static_cast<size_t>(s.native);
    return safe(row < comp.alpha.units.size() ? comp.alpha.units[row].name : "Native" + std::to_string(s.native)) +
           slot;
  }
  std::string n = safe(comp.chassis_name(s.chassis)) + "-" + safe(comp.weapon_name(s.weapon)) + "-" +
                  safe(comp.armour_name(s.armour)) + "-" + safe(s.reactor ? comp.reactor_name(s.reactor) : "No_Reactor");
  for (int bit = 0; bit < 32; ++bit)
    if (s.abilities & (1u << bit)) n.append(1, '-').append(safe(comp.ability_name(bit)));
  return n + slot;
}

core::Result<Unit> build_unit(const Components& comp, const UnitSpec& in, const AnimOffsets& offsets) {
  Unit u;
  u.spec = in;
  UnitSpec& s = u.spec;
  if (s.counter < 0)
    return core::make_error(core::ErrorKind::usage,
                            "the animation counter must be >= 0, got " + std::to_string(s.counter));
  s.faction = std::clamp(s.faction, 0, 7);  // engine-units §2.2: VEH+0xE clamped to 0..7
  if (s.native) {
    // engine-units §1: prototypes 8-10 take chassis, weapon, armour from #UNITS rows 8-10.
    if (s.native < kNativeMindWorms || s.native > kNativeLocusts)
      return core::make_error(core::ErrorKind::usage,
                              "native must be prototype 8, 9 or 10, got " + std::to_string(s.native));
    if (comp.alpha.units.size() <= static_cast<size_t>(s.native))
      return core::make_error(core::ErrorKind::not_found,
                              "alpha.txt #UNITS has no row " + std::to_string(s.native));
    const auto& row = comp.alpha.units[static_cast<size_t>(s.native)];
    s.chassis = row.chassis, s.weapon = row.weapon, s.armour = row.armour, s.abilities = row.abilities;
  }
  const auto in_range = [](int v, size_t n) { return v >= 0 && static_cast<size_t>(v) < n; };
  if (!in_range(s.chassis, std::min(comp.alpha.chassis.size(), chassis_table().size())))
    return core::make_error(core::ErrorKind::usage,
                            "chassis id " + std::to_string(s.chassis) + " out of range");
  if (!in_range(s.weapon, comp.alpha.weapons.size()))
    return core::make_error(core::ErrorKind::usage,
                            "weapon id " + std::to_string(s.weapon) + " out of range");
  if (!in_range(s.armour, std::min(comp.alpha.defenses.size(), armour_table().size())))
    return core::make_error(core::ErrorKind::usage,
                            "armour id " + std::to_string(s.armour) + " out of range");
  if (s.reactor < 0 || static_cast<size_t>(s.reactor) > comp.alpha.reactors.size())
    return core::make_error(core::ErrorKind::usage, "reactor must be 0 (none) or 1.." +
                                                        std::to_string(comp.alpha.reactors.size()) +
                                                        ", got " + std::to_string(s.reactor));
  u.name = unit_name(comp, s);

  // engine-units §2.4: the tweak uses the prototype's chassis and weapon index.
  const ScaleTweak tw = scale_tweak(s.chassis, s.weapon);
  u.scale_num = tw.num, u.scale_den = tw.den;
  u.scale_rules.push_back(tw.cite);

  if (s.native) {
    // engine-units §2.5 / engine-details §5.1. The zeroed game state's level is 0,
    // plus 1 for proto 10 with faction 0.
    const int level = s.native_level >= 0 ? s.native_level : (s.faction == 0 && s.native == kNativeLocusts ? 1 : 0);
    UnitPart p;
    p.rule = "§5.1 / engine-units §2.5 native prototype " + std::to_string(s.native);
    if (s.native == kNativeLocusts) {
      const int l = std::clamp(level, 0, 7);
      u.scale_num *= 5 + l, u.scale_den *= 8;
      p.file = "nlc.cvr", p.frame = s.counter, p.frame_rule = FrameRule::kCounter;
    } else {
      const int l = std::clamp(level, 0, 6);
      u.scale_num *= (s.native == kNativeMindWorms ? 12 : 6) + l, u.scale_den *= 8;
      p.file = s.native == kNativeMindWorms ? "nw.cvr" : "ni.cvr";
      p.frame = 30 + s.counter % 5, p.frame_rule = FrameRule::kNative;
    }
    u.scale_rules.push_back("engine-units §2.5 native size (level " + std::to_string(level) + ")");
    u.parts.push_back(std::move(p));
    u.built_chassis = s.chassis;
    return u;
  }

  const auto& weapon = comp.alpha.weapons[static_cast<size_t>(s.weapon)];
  const auto& armour_def = comp.alpha.defenses[static_cast<size_t>(s.armour)];
  const ArmourRow& arm = armour_table()[static_cast<size_t>(s.armour)];
  // §5.1 / engine-units §2.6: a Probe Team speeder with armour defence <= 1 is built as chassis 0.
  u.built_chassis = (s.weapon == kProbeTeam && s.chassis == kSpeeder && armour_def.rating <= 1) ? kInfantry : s.chassis;
  const Ctx c{u.built_chassis, s.weapon, weapon.mode, s.armour, arm.class0, s.reactor, s.counter, s.faction};

  Builder b{c, offsets, u.parts, SubBuilder::kChassis};
  b.add_all(chassis_table()[static_cast<size_t>(c.chassis)]);
  b.by = SubBuilder::kWeapon;
  add_weapon(b, comp);
  add_armour(b, arm);
  b.by = SubBuilder::kReactor;
  add_reactor(b, s.abilities);
  b.by = SubBuilder::kAbility;
  for (const auto& row : ability_table())
    if (s.abilities & (1u << row.id)) b.add_all(row);

  if (s.armour == kArmourSheath) {  // engine-details §3.4 overlay pass (see the header)
    Builder ob{c, offsets, u.overlay, SubBuilder::kArmour};
    add_sheath_overlay(ob);
  }
  return u;
}

}  // namespace cvrsplat::units
