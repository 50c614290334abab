// cvrsplat::render — internal: a projection's fixed-point matrix and steps.
//
// engine-details §2: the matrix P is rounded to 24.8 half away from zero and
// the 26 direction steps are exact integer sums of that rounded matrix (x, y
// and, shifted left by 8, z). The object pass (prepare.cpp) and the shadow
// pass (shadow.cpp, engine-details §4: "rounds and steps it exactly as in
// §2") share this one implementation. A prepared object keeps only the
// rounded matrix: the steps follow from it, and only the scalar walk
// (walk.h) takes them, so it derives them per object rather than every
// view copying 312 bytes per object (the SIMD kernel multiplies by Mr).
#pragma once

#include <cstdint>

#include "core/model.h"
#include "render/camera.h"

namespace cvrsplat::render::detail {

inline void fixed_matrix(const float P[9], int32_t mr[9]) {
  for (int i = 0; i < 9; ++i) mr[i] = round_fixed(P[i]);
}

struct Steps {
  int32_t x[26], y[26];
  uint32_t z[26];  // (Mr_z·δ) << 8
};

inline void fixed_steps(const int32_t mr[9], Steps& s) {
  const auto& dirs = core::direction_steps();
  for (int d = 0; d < 26; ++d) {
    const int dx = dirs[d].dx, dy = dirs[d].dy, dz = dirs[d].dz;
    // Unsigned so that wrap-around is defined, as the game's registers wrap.
    s.x[d] = int32_t(uint32_t(mr[0]) * uint32_t(dx) + uint32_t(mr[1]) * uint32_t(dy) +
                     uint32_t(mr[2]) * uint32_t(dz));
    s.y[d] = int32_t(uint32_t(mr[3]) * uint32_t(dx) + uint32_t(mr[4]) * uint32_t(dy) +
                     uint32_t(mr[5]) * uint32_t(dz));
    s.z[d] = (uint32_t(mr[6]) * uint32_t(dx) + uint32_t(mr[7]) * uint32_t(dy) +
              uint32_t(mr[8]) * uint32_t(dz)) << 8;
  }
}

}  // namespace cvrsplat::render::detail
