// cvrsplat::render — internal: a projection's fixed-point matrix and steps.
//
// engine-details §2: the matrix P is rounded to 24.8 half away from zero and
// the 26 direction steps are exact integer sums of that rounded matrix (x, y
// and, shifted left by 8, z). The object pass (prepare.cpp) and the shadow
// pass (shadow.cpp, engine-details §4: "rounds and steps it exactly as in
// §2") share this one implementation.
#pragma once

#include <cstdint>

#include "core/model.h"
#include "render/camera.h"

namespace cvrsplat::render::detail {

inline void fixed_steps(const float P[9], int32_t mr[9], int32_t step_x[26], int32_t step_y[26],
                        uint32_t step_z[26]) {
  for (int i = 0; i < 9; ++i) mr[i] = round_fixed(P[i]);
  const auto& dirs = core::direction_steps();
  for (int d = 0; d < 26; ++d) {
    const int dx = dirs[d].dx, dy = dirs[d].dy, dz = dirs[d].dz;
    // Unsigned so that wrap-around is defined, as the game's registers wrap.
    step_x[d] = int32_t(uint32_t(mr[0]) * uint32_t(dx) + uint32_t(mr[1]) * uint32_t(dy) +
                        uint32_t(mr[2]) * uint32_t(dz));
    step_y[d] = int32_t(uint32_t(mr[3]) * uint32_t(dx) + uint32_t(mr[4]) * uint32_t(dy) +
                        uint32_t(mr[5]) * uint32_t(dz));
    step_z[d] = (uint32_t(mr[6]) * uint32_t(dx) + uint32_t(mr[7]) * uint32_t(dy) +
                 uint32_t(mr[8]) * uint32_t(dz)) << 8;
  }
}

}  // namespace cvrsplat::render::detail
