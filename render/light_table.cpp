#include "render/light_table.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace cvrsplat::render {

// engine-render §1.3: the closed form reproduces every reachable entry
// (j = 0..2136) of the game's table; j = 2137..2139 is zero padding.
uint8_t light_table_entry(int r, int j) {
  if (r < 0 || r >= kLtRows || j < 0 || j >= 2137) return 0;
  const double pi = std::numbers::pi;
  const double S = (pi / 2) / 23;
  const int q = j + 88;
  const int B = std::min(q / 89, 23);
  const int t = q % 89;
  const double c = std::sin(B * S) * std::cos(t * 2 * pi / 89) * std::sin(r * S) +
                   std::cos(B * S) * std::cos(r * S);
  const double alpha = std::acos(std::min(std::fabs(c), 1.0));
  const double level = std::floor(23 - alpha / S + 0.5);
  return uint8_t(std::clamp(level, 0.0, 23.0));
}

const uint8_t* light_table() {
  static const std::vector<uint8_t> table = [] {
    std::vector<uint8_t> t(size_t(kLtRows) * kLtCols + 4, 0);
    for (int r = 0; r < kLtRows; ++r)
      for (int j = 0; j < kLtCols; ++j) t[size_t(r) * kLtCols + j] = light_table_entry(r, j);
    return t;
  }();
  return table.data();
}

// engine-render §1.1 steps 2–5, with the game's float constants
// (0x67a354 = 23/(π/2), 0x67a350 = 89/(2π), 0x67a358 = 2π as float32).
LightAngles quantise_light(double x, double y, double z) {
  // A non-finite light (from a broken matrix in untrusted data) has no angle.
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return LightAngles{};
  if (z < 0) { x = -x; y = -y; z = -z; }  // hemisphere fold
  const double theta = z >= 1 ? 0.0 : std::acos(z);
  double phi = std::atan2(y, x);
  if (phi < 0) phi += double(6.2831855f);
  LightAngles a;
  a.a2L = std::clamp(int(theta * double(14.642254f) + 0.5), 0, 23);
  a.a1L = int(phi * double(14.164789f) + 0.5);
  if (a.a1L >= 89) a.a1L = 0;  // cmp eax,0x59; jne; xor eax,eax
  if (a.a1L < 0) a.a1L = 0;
  return a;
}

}  // namespace cvrsplat::render
