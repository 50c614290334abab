// cvrsplat::units — the unit colour tables: faction paint, armour tints, the
// Probability Sheath overlay.
//
// A ColourTable maps [shade level 0..23][material colour 0..255] to a game
// palette index, laid out like Model::shade, and replaces a part's own shade
// table when it is added with a table (engine-details §3.1–3.2).
//  - tint_table: the game's multiply tint (engine-units §2.3, 0x4251d2):
//    T[L][c] = nearest(trunc(pal[shade[L][c]].ch · pal[k].ch / 255)) per channel.
//  - Faction tables T_f use VBP's shade table and k = #VEHICLECOLORING[f] + 10;
//    the armour tables use k = #ARMORCOLORING[i] + 10 for Plasma, Silksteel,
//    Neutronium, Antimatter (engine-units §2.3, engine-details §3.4).
//  - level_table: T[L][c] = L (0x782008), the Probability Sheath overlay pass.
//  - sheath_blend_table (0x6f04f4): row L remaps a destination index d to d
//    blended toward colour #ARMORCOLORING_TRANS+10 by p% (p from begin% to end%).
//    INFERRED: 0x5ec878 is not fully specified; we take the blend as
//    trunc((pal[d]·(100−p) + pal[colour]·p)/100) per channel, matched with
//    nearest(), for d in 10..245, and d itself outside that range.
// Cost: a tint table is 256 nearest searches plus 6144 lookups.
#pragma once

#include <array>
#include <cstdint>

#include "units/game_text.h"
#include "core/model.h"
#include "units/game_palette.h"
#include "render/view.h"

namespace cvrsplat::units {

// ColourTable ([level][colour] -> index) is render/view.h's.

render::ColourTable tint_table(const render::ColourTable& shade, const GamePalette& pal, uint8_t k);
render::ColourTable level_table();
render::ColourTable sheath_blend_table(const GamePalette& pal, uint8_t colour, int begin_percent, int end_percent);

// Armour tables, in #ARMORCOLORING order.
enum class ArmourTint : uint8_t { kPlasma = 0, kSilksteel = 1, kNeutronium = 2, kAntimatter = 3 };

struct UnitColours {
  std::array<render::ColourTable, 8> faction{};  // by faction slot 0..7
  std::array<render::ColourTable, 4> armour{};   // by ArmourTint
  render::ColourTable level{};                   // Probability Sheath overlay (0x782008)
  render::ColourTable sheath{};                  // Probability Sheath blend (0x6f04f4), INFERRED
};

// The palette indices the tables tint with.
struct ColourKeys {
  std::array<uint8_t, 8> faction{};
  std::array<uint8_t, 4> armour{};
  uint8_t trans = 0;
  int trans_begin = 0, trans_end = 0;
};
// system.txt's values + 10 (engine-units §2.1).
ColourKeys colour_keys(const units::SystemColours& sys);
// The exe's fallbacks when system.txt is absent (engine-details §3.3, engine-units §2.1:
// 0x4240e0; armour defaults 0). INFERRED: they are final palette indices (no +10),
// and the Probability Sheath has no default (colour 0, 0%).
ColourKeys exe_default_colour_keys();

// All tables from VBP.cvr's shade table, the game palette and the keys.
UnitColours unit_colours(const core::Model& vbp, const GamePalette& pal, const ColourKeys& keys);

}  // namespace cvrsplat::units
