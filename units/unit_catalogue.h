// cvrsplat::units — which unit designs the game lets a player build, and the
// catalogue of them that `cvrsplat units` renders.
//
// The rule (design_allowed), from alpha.txt and engine-details §5:
//  1. no component whose alpha.txt prerequisite is "Disable" (alpha.txt's
//     marker for items players never get: the Alien Artifact);
//  2. the missile chassis (alpha.txt's Missile flag) carries exactly the
//     payloads its builder draws, Planet Buster (13) and Conventional Payload
//     (20) (§5.2, §5.3), and those payloads go on no other chassis;
//  3. a missile has no armour (No Armor only): §5.4 draws no armour on it and
//     the game's workshop offers none (INFERRED from the game, not from code);
//  4. a reactor, 1..4 (0 exists only for natives);
//  5. abilities obey alpha.txt #ABILITIES flags (its header comment): the
//     triad bits, combat / terraformer / non-combat bits, not for probe
//     teams, not for psi units (offence or rating -1), transport only, not
//     for fast units (INFERRED: speed > 1). Everything else is allowed.
// Natives (prototypes 8-10) are not designs; the catalogue can add them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "units/components.h"
#include "units/unit_builder.h"

namespace cvrsplat::units {

// Ok, or an Error saying which rule the design breaks.
core::Status design_allowed(const Components& comp, const UnitSpec& spec);

struct CatalogueFilter {
  std::vector<int> chassis, weapons, armours, reactors;  // empty: all
  int faction = 1;
  int counter = 0;
  bool natives = false;  // append Mind Worms, Isle, Locusts
};

// Every allowed design matching the filter, ordered by chassis, weapon, armour, reactor.
std::vector<UnitSpec> unit_catalogue(const Components& comp, const CatalogueFilter& filter);

}  // namespace cvrsplat::units
