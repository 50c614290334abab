#include "units/unit_catalogue.h"

#include <algorithm>

namespace cvrsplat::units {
namespace {

bool disabled(const std::string& preq) { return preq == "Disable"; }

bool missile_payload(int weapon) { return weapon == kPlanetBuster || weapon == kConventionalPayload; }

// #ABILITIES flag bits (alpha.txt's header comment).
enum AbilityFlag : uint32_t {
  kLand = 1u << 0, kSea = 1u << 1, kAir = 1u << 2, kCombatUnits = 1u << 3, kTerraformers = 1u << 4,
  kNoncombat = 1u << 5, kNotProbe = 1u << 6, kNotPsi = 1u << 7, kTransportOnly = 1u << 8, kNotFast = 1u << 9,
};

core::Status ability_allowed(const Components& comp, const UnitSpec& s, size_t row) {
  const auto& ab = comp.alpha.abilities[row];
  const auto& ch = comp.alpha.chassis[static_cast<size_t>(s.chassis)];
  const auto& w = comp.alpha.weapons[static_cast<size_t>(s.weapon)];
  const auto& a = comp.alpha.defenses[static_cast<size_t>(s.armour)];
  const std::string who = "ability " + ab.name + ": ";
  if (disabled(ab.preq))
    return core::make_error(core::ErrorKind::usage, who + "not available (prerequisite Disable)");
  const uint32_t triad_bit = ch.triad == units::kLand ? kLand : ch.triad == units::kSea ? kSea : kAir;
  if (!(ab.flags & triad_bit))
    return core::make_error(core::ErrorKind::usage,
                            who + "not allowed for the triad of " + comp.chassis_name(s.chassis));
  const uint32_t kind_bit = w.mode < 3 ? kCombatUnits : w.mode == kModeFormer ? kTerraformers : kNoncombat;
  if (!(ab.flags & kind_bit))
    return core::make_error(core::ErrorKind::usage, who + "not allowed with " + w.name);
  if ((ab.flags & kNotProbe) && w.mode == kModeProbe)
    return core::make_error(core::ErrorKind::usage, who + "not allowed for probe teams");
  if ((ab.flags & kNotPsi) && (w.offence < 0 || a.rating < 0))
    return core::make_error(core::ErrorKind::usage, who + "not allowed for psi units");
  if ((ab.flags & kTransportOnly) && w.mode != kModeTransport)
    return core::make_error(core::ErrorKind::usage, who + "transport units only");
  if ((ab.flags & kNotFast) && ch.speed > 1)
    return core::make_error(core::ErrorKind::usage, who + "not allowed for fast-moving units");
  return core::Ok{};
}

}  // namespace

core::Status design_allowed(const Components& comp, const UnitSpec& s) {
  const auto& A = comp.alpha;
  if (s.native) return core::make_error(core::ErrorKind::usage, "natives are not designs");
  if (s.chassis < 0 || static_cast<size_t>(s.chassis) >= A.chassis.size() || s.weapon < 0 ||
      static_cast<size_t>(s.weapon) >= A.weapons.size() || s.armour < 0 ||
      static_cast<size_t>(s.armour) >= A.defenses.size())
    return core::make_error(core::ErrorKind::usage, "component id out of range");
  const auto& ch = A.chassis[static_cast<size_t>(s.chassis)];
  const auto& w = A.weapons[static_cast<size_t>(s.weapon)];
  const auto& a = A.defenses[static_cast<size_t>(s.armour)];
  if (disabled(ch.preq))
    return core::make_error(core::ErrorKind::usage,
                            comp.chassis_name(s.chassis) + " is not available (prerequisite Disable)");
  if (disabled(w.preq))
    return core::make_error(core::ErrorKind::usage, w.name + " is not available (prerequisite Disable)");
  if (disabled(a.preq))
    return core::make_error(core::ErrorKind::usage, a.name + " is not available (prerequisite Disable)");
  if (ch.missile && !missile_payload(s.weapon))
    return core::make_error(core::ErrorKind::usage,
                            "a missile carries only a missile payload, not " + w.name);
  if (!ch.missile && missile_payload(s.weapon))
    return core::make_error(core::ErrorKind::usage, w.name + " goes only on the missile chassis");
  if (ch.missile && s.armour != kArmourNone)
    return core::make_error(core::ErrorKind::usage, "a missile has no armour");
  if (s.reactor < 1 || static_cast<size_t>(s.reactor) > A.reactors.size())
    return core::make_error(core::ErrorKind::usage, "a design needs a reactor");
  if (disabled(A.reactors[static_cast<size_t>(s.reactor - 1)].preq))
    return core::make_error(core::ErrorKind::usage, "reactor not available");
  for (size_t row = 0; row < 32; ++row) {
    if (!(s.abilities & (1u << row))) continue;
    if (row >= A.abilities.size())
      return core::make_error(core::ErrorKind::not_found,
                              "ability bit " + std::to_string(row) + " has no alpha.txt row");
    if (auto st = ability_allowed(comp, s, row); !st) return st;
  }
  return core::Ok{};
}

std::vector<UnitSpec> unit_catalogue(const Components& comp, const CatalogueFilter& f) {
  const auto pick = [](const std::vector<int>& chosen, int v) {
    return chosen.empty() || std::find(chosen.begin(), chosen.end(), v) != chosen.end();
  };
  std::vector<UnitSpec> out;
  const int nc = static_cast<int>(comp.alpha.chassis.size()), nw = static_cast<int>(comp.alpha.weapons.size()),
            na = static_cast<int>(comp.alpha.defenses.size()), nr = static_cast<int>(comp.alpha.reactors.size());
  for (int c = 0; c < nc; ++c) {
    if (!pick(f.chassis, c)) continue;
    for (int w = 0; w < nw; ++w) {
      if (!pick(f.weapons, w)) continue;
      for (int a = 0; a < na; ++a) {
        if (!pick(f.armours, a)) continue;
        for (int r = 1; r <= nr; ++r) {
          if (!pick(f.reactors, r)) continue;
          UnitSpec s;
          s.chassis = c, s.weapon = w, s.armour = a, s.reactor = r, s.faction = f.faction, s.counter = f.counter;
          if (design_allowed(comp, s)) out.push_back(s);
        }
      }
    }
  }
  if (f.natives)
    for (int n : {kNativeMindWorms, kNativeIsle, kNativeLocusts}) {
      UnitSpec s;
      s.native = n, s.faction = f.faction, s.counter = f.counter, s.reactor = 0;
      out.push_back(s);
    }
  return out;
}

}  // namespace cvrsplat::units
