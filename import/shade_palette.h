// cvrsplat::import — palette and shade table [24][256] for true-colour input.
//
// build_shading turns up to 236 input colours (with voxel counts as weights)
// into a Model's palette, shade table and, when asked, MATERIAL:
// - each used input colour gets a material index 10, 11, ... (more than 236
//   colours: the 236 most used are kept, the rest use the nearest kept one in
//   OKLab); first_index/last_index are 10/245 and palette entries 0–9 and
//   246–255 stay reserved (black, as in the real files) and are never used;
// - level L of a colour is the colour lit at the angle a level stands for
//   (engine-render §1.3: level = 23 − angle to the light axis / 3.913°), by
//   Lambert with a small ambient term, scaled so that the input colour itself
//   sits at face_level(), the level the game's default light gives a face
//   turned straight to it;
// - the 236 free palette entries hold those shaded colours, or their weighted
//   k-means clusters in OKLab when there are more; the input colours are kept
//   exact while there are at most 118 of them;
// - shade[L][m] is the nearest palette entry in OKLab; MATERIAL holds the
//   R5G5B5 of the exact shaded colour (unused columns: of the mapped entry).
// Deterministic; cost O(colours · 24 · 236 · iterations).
#pragma once

#include <array>
#include <cstdint>

#include "core/model.h"

namespace cvrsplat::import {

using Rgb8 = std::array<uint8_t, 3>;

// Returns, for every input index, its material index (unused inputs: 10).
std::array<uint8_t, 256> build_shading(const std::array<Rgb8, 256>& colours,
                                       const std::array<uint32_t, 256>& weight, bool material,
                                       core::Model& model);

// The game's level for normal code n under a light whose quantised angles
// are (a2L, a1L): the closed form of the static table LT (engine-render §1.3).
int engine_level(int a2L, int a1L, uint16_t n);
// (a2L, a1L) of a light direction in the object frame (engine-render §1.1 steps 2–5).
std::array<int, 2> light_angles(const core::Vec3f& light);
// engine_level of the code nearest the default light (−1, 1, 1)/√3 at facing 0.
int face_level();

}  // namespace cvrsplat::import
