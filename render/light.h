// cvrsplat::render — the two lights of a unit view, as the game holds them.
//
// The shading light (ViewSpec::light) is a float32 unit vector in the world
// frame after the facing rotation. The exe's built-in value at 0x68b9c0 is
// (−1, 1, 1)/√3 stored as ±0.57735f; at startup the shipped game overwrites
// it from system.txt `#VEH_LIGHT_DIR_MAP 6, 4, 15`, normalised in double and
// stored as float32 (engine-details §7, "The shipped light"). That is the
// light players see and the default of every view.
//
// The shadow vector is not derived from the shading light: the game builds
// it from hard-coded constants as C⁻¹·(−1, 1, 1)/√3 (0x4c920c), whatever
// VEH_LIGHT_DIR_MAP says (ViewSpec::shadow_light overrides it).
#pragma once

#include <optional>

#include "core/model.h"

namespace cvrsplat::render {

// (6, 4, 15)/√277 as float32: bits 3eb8941f 3e761ad3 3f66b926.
inline constexpr core::Vec3f kShippedLight{0.36050507f, 0.24033670f, 0.90126264f};
// The exe's built-in vector, as the float32 constants it stores.
inline constexpr core::Vec3f kBuiltinLight{-0.57735f, 0.57735f, 0.57735f};

// (x, y, z) normalised in double precision and stored as float32, as the
// game's 0x6445c0 does; nullopt for a zero or non-finite vector (the game
// would store NaN).
std::optional<core::Vec3f> light_vector(double x, double y, double z);

}  // namespace cvrsplat::render
