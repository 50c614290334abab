// cvrsplat::import — unit vector → 11-bit normal code (inverse of cvr-format §3.1).
//
// The code stores only an axis: decoded normals lie in the c2 >= 0 hemisphere
// and the game lights both signs alike (engine-render §1.3). encode_normal
// therefore returns the code whose decoded vector is nearest to +n or -n
// (largest |dot|), which is the exact nearest code after folding. Any finite
// non-zero vector is accepted (it is normalised); a zero or non-finite vector
// gives code 0 (the pole). Cost: a few dozen table entries (those within
// 3.25° of ±n, a whole row near the pole) plus a few atan2/asin calls; the
// answer is bit-for-bit that of encode_normal_reference, the brute force over
// all 2048 entries (float |dot|, the lowest code among equal scores), which
// is kept as the specification and for the tests.
//
// kNormalGridWorstDeg bounds the angle between a unit vector and the decoded
// vector of its code: half a polar step (90°/23/2) and half an azimuth step
// (360°/88/2) combined.
#pragma once

#include <cstdint>

#include "core/model.h"

namespace cvrsplat::import {

uint16_t encode_normal(const core::Vec3f& n);
uint16_t encode_normal_reference(const core::Vec3f& n);

inline constexpr double kNormalGridWorstDeg = 2.8300;  // sqrt(1.9565² + 2.0455²)

}  // namespace cvrsplat::import
