#include "units/unit_parts.h"

namespace cvrsplat::units {

const char* variant_name(AddVariant v) {
  switch (v) {
    case AddVariant::kAddObject: return "add_object";
    case AddVariant::kAddObjectOffset: return "add_object_offset";
    case AddVariant::kAddObjectTable: return "add_object_table";
    case AddVariant::kAddObjectTableOffset: return "add_object_table_offset";
  }
  return "?";
}

const char* builder_name(SubBuilder b) {
  switch (b) {
    case SubBuilder::kChassis: return "chassis";
    case SubBuilder::kWeapon: return "weapon";
    case SubBuilder::kArmour: return "armour";
    case SubBuilder::kReactor: return "reactor";
    case SubBuilder::kAbility: return "ability";
  }
  return "?";
}

AddVariant UnitPart::variant() const {
  const bool table_set = table != PartTable::kOwn, moved = offset_from != PartOffset::kNone;
  if (table_set) return moved ? AddVariant::kAddObjectTableOffset : AddVariant::kAddObjectTable;
  return moved ? AddVariant::kAddObjectOffset : AddVariant::kAddObject;
}

core::Vec3f anim_delta(const core::Model& m) {
  // 0x456063–0x4562f7: only a file with exactly 2 frames gives an offset.
  if (m.frames != 2 || m.objects.empty() || m.objects[0].anim.location.size() < 2) return {};
  const auto& loc = m.objects[0].anim.location;
  return {loc[1][0] - loc[0][0], loc[1][1] - loc[0][1], loc[1][2] - loc[0][2]};
}

}  // namespace cvrsplat::units
