// cvrsplat::units — a built unit as JSON: what it is and the parts it draws,
// for the `meta.cvrsplat` block of unit sheets and `cvrsplat unit`'s output.
// Keys in a fixed order, so the same unit always gives the same bytes.
#pragma once

#include <string>
#include <vector>

#include "units/components.h"
#include "units/unit_builder.h"

namespace cvrsplat::units {

// {"name", "chassis", "weapon", "armour", "reactor", "abilities", "ids",
//  "faction_slot", "slot_name", "counter", "built_chassis", "scale_num",
//  "scale_den", "scale_rules", "parts": [{"file", "variant", "table",
//  "offset", "frame", "rule"}], "overlay": [...]} (natives: "native").
std::string unit_json(const Components& comp, const Unit& unit, const std::string& slot_name,
                      const std::vector<std::string>& images = {});

}  // namespace cvrsplat::units
