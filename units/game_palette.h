// cvrsplat::units — the game palette the unit colour tables are built in.
//
// Game index i+10 is PALETTE.PCX colour i for i = 0..235; indices 0..9 and
// 246..255 are the 20 Windows static colours (engine-details §7). nearest()
// is the game's nearest-colour search (0x5ecee7): smallest squared RGB
// distance over all 256 entries, the first minimum wins (engine-units §2.3).
#pragma once

#include <array>
#include <cstdint>

#include "units/pcx.h"

namespace cvrsplat::units {

using units::Rgb;

struct GamePalette {
  std::array<Rgb, 256> rgb{};

  // Index of the entry nearest to c (squared distance, lowest index on ties).
  uint8_t nearest(const Rgb& c) const;
};

// The 20 static colours at 0..9 and 246..255 (engine-details §7).
const std::array<Rgb, 20>& windows_static_colours();

GamePalette game_palette(const units::PcxPalette& pcx);

}  // namespace cvrsplat::units
