// cvrsplat::units — the game's unit components, named as alpha.txt names them.
//
// Components wraps alpha.txt's lists (engine-units §1): component ids are the
// 0-based rows of #CHASSIS, #WEAPONS, #DEFENSES and #ABILITIES; a reactor id
// is the prototype byte, 1 = Fission .. 4 = Singularity (row + 1; 0 = none).
// The find_* functions accept user input case-insensitively: the full or the
// short name, with ' ', '_' and '-' equal and a leading apostrophe optional
// ("copter" finds "'Copter", "chaos_gun" finds "Chaos Gun", "fusion" the
// reactor "Fusion Reactor"), else the one name holding the input as whole
// words ("sheath" finds "Probability Sheath"); an unknown or ambiguous name
// is an Error that lists the valid names.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "units/game_text.h"
#include "core/result.h"

namespace cvrsplat::units {

// Weapon modes of alpha.txt #WEAPONS (its header comment).
inline constexpr int kModeTransport = 7, kModeColony = 8, kModeFormer = 9, kModeSupply = 10, kModeProbe = 11,
                     kModeArtifact = 12;
// Ids the builder tests directly (engine-details §5).
inline constexpr int kInfantry = 0, kSpeeder = 1, kHovertank = 2, kFoil = 3, kCruiser = 4, kNeedlejet = 5,
                     kCopter = 6, kGravship = 7, kMissile = 8;
inline constexpr int kPlanetBuster = 13, kProbeTeam = 18, kAlienArtifact = 19, kConventionalPayload = 20;
inline constexpr int kArmourNone = 0, kArmourPhoton = 4, kArmourSheath = 5, kArmourStasis = 8, kArmourPsi = 9;

struct Components {
  units::AlphaLists alpha;

  core::Result<int> find_chassis(std::string_view name) const;
  core::Result<int> find_weapon(std::string_view name) const;
  core::Result<int> find_armour(std::string_view name) const;
  core::Result<int> find_reactor(std::string_view name) const;  // 1..4
  core::Result<int> find_ability(std::string_view name) const;  // row = mask bit

  // Display names: alpha.txt's name without a leading apostrophe.
  std::string chassis_name(int id) const;
  std::string weapon_name(int id) const;
  std::string armour_name(int id) const;
  std::string reactor_name(int r) const;  // "" for 0
  std::string ability_name(int row) const;

  // Display names of each list in id order, for --help.
  std::vector<std::string> chassis_names() const;
  std::vector<std::string> weapon_names() const;
  std::vector<std::string> armour_names() const;
  std::vector<std::string> reactor_names() const;
  std::vector<std::string> ability_names() const;
};

// Lower case, '_'/'-' as ' ', runs of spaces as one, a leading apostrophe dropped.
std::string normalise_name(std::string_view s);

}  // namespace cvrsplat::units
