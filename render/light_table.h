// cvrsplat::render — the game's light-level table and light quantisation.
//
// LT is the engine's static 24 × 2140 byte table (engine-render §1.3), built
// here from its closed form, never copied from the game. A view takes the
// light into each object's voxel frame, folds it to z >= 0 and quantises it
// to (a2L, a1L) (§1.1); every voxel's level is then LT[a2L][n + 89 − a1L]
// for its raw 11-bit normal code n, i.e. light_row(a2L, a1L)[n].
#pragma once

#include <array>
#include <cstdint>

namespace cvrsplat::render {

inline constexpr int kLtRows = 24;
inline constexpr int kLtCols = 2140;

// The whole table, row-major; 4 zero bytes follow the last row so that a
// 32-bit gather at any reachable byte offset stays inside the allocation.
// Rows are computed once, on first use, thread-safely; this call builds all 24.
const uint8_t* light_table();

// Row r (0..23) of light_table(), built on first use without building the others.
const uint8_t* light_table_row(int r);

// LT[r][j] from the closed form (0..23; the unreachable padding j >= 2137 is 0).
uint8_t light_table_entry(int r, int j);

struct LightAngles {
  int a2L = 0;  // polar step 0..23
  int a1L = 0;  // azimuth step 0..88
};

// §1.1 steps 2–5 for a light vector already in the object's voxel frame (not
// normalised: θ = acos of its raw z, engine-details §7).
LightAngles quantise_light(double x, double y, double z);

// Pointer p with p[n] = LT[a2L][n + 89 − a1L] for n = 0..2047 (§1.1 step 6).
inline const uint8_t* light_row(LightAngles a) {
  return light_table_row(a.a2L) + 89 - a.a1L;
}

}  // namespace cvrsplat::render
