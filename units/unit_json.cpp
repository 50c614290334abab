#include "units/unit_json.h"

#include <nlohmann/json.hpp>

#include "io/json_text.h"

namespace cvrsplat::units {
namespace {

using ordered = nlohmann::ordered_json;

const char* table_name(PartTable t) {
  switch (t) {
    case PartTable::kOwn: return "own";
    case PartTable::kFaction: return "faction";
    case PartTable::kArmour: return "armour";
    case PartTable::kLevel: return "level";
  }
  return "?";
}

const char* tint_name(ArmourTint t) {
  static const char* kNames[] = {"plasma", "silksteel", "neutronium", "antimatter"};
  return kNames[static_cast<int>(t)];
}

ordered parts_json(const std::vector<UnitPart>& parts) {
  ordered out = ordered::array();
  for (const auto& p : parts) {
    ordered j;
    j["file"] = p.file;
    j["variant"] = variant_name(p.variant());
    j["table"] = p.table == PartTable::kArmour ? std::string("armour:") + tint_name(p.tint) : table_name(p.table);
    j["offset"] = {p.offset[0], p.offset[1], p.offset[2]};
    j["frame"] = p.frame;
    j["rule"] = p.rule;
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

std::string unit_json(const Components& comp, const Unit& u, const std::string& slot_name,
                      const std::vector<std::string>& images) {
  const UnitSpec& s = u.spec;
  ordered j;
  j["name"] = u.name;
  if (s.native) j["native"] = s.native;
  j["chassis"] = comp.chassis_name(s.chassis);
  j["weapon"] = comp.weapon_name(s.weapon);
  j["armour"] = comp.armour_name(s.armour);
  j["reactor"] = comp.reactor_name(s.reactor);
  ordered abilities = ordered::array();
  for (int bit = 0; bit < 32; ++bit)
    if (s.abilities & (1u << bit)) abilities.push_back(comp.ability_name(bit));
  j["abilities"] = abilities;
  j["ids"] = {s.chassis, s.weapon, s.armour, s.reactor};
  j["faction_slot"] = s.faction;
  j["slot_name"] = slot_name;
  j["counter"] = s.counter;
  j["built_chassis"] = u.built_chassis;
  j["scale_num"] = u.scale_num;
  j["scale_den"] = u.scale_den;
  j["scale_rules"] = u.scale_rules;
  j["parts"] = parts_json(u.parts);
  j["overlay"] = parts_json(u.overlay);
  if (!images.empty()) j["images"] = images;
  return io::json_text(j, 1) + "\n";
}

}  // namespace cvrsplat::units
