#include "core/normal_code.h"

#include <cmath>

namespace cvrsplat::core {

uint16_t encode_normal(const Vec3f& n) {
  const float len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  if (!(len2 > 0.f) || !std::isfinite(len2)) return 0;
  // Brute force over the decoded table: exact, and the fold to the stored
  // hemisphere (§3.1 "the sign is not stored") is the |dot| below.
  const auto& table = normal_table();
  uint16_t best = 0;
  float best_dot = -1.f;
  for (int c = 0; c < 2048; ++c) {
    const Vec3f& t = table[c];
    const float d = std::fabs(t[0] * n[0] + t[1] * n[1] + t[2] * n[2]);
    if (d > best_dot) {
      best_dot = d;
      best = uint16_t(c);
    }
  }
  return best;
}

}  // namespace cvrsplat::core
