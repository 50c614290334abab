#include "import/normal_code.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cvrsplat::import {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPolar = (kPi / 2) / 23;  // row step of normal_table() (cvr-format §3.1)
constexpr double kAzimuth = 2 * kPi / 88;  // azimuth step
// Every code whose |dot| can equal the maximum lies within kReach of +n or -n:
// the best exact code is within kNormalGridWorstDeg (2.83°), and float rounding
// of the table and of the dot moves an angle by about 1e-3° at most.
constexpr double kReach = 3.25 * kPi / 180;

// The one score both searches use, so that their float arithmetic is the same.
inline float score(const core::Vec3f& t, const core::Vec3f& n) { return std::fabs(t[0] * n[0] + t[1] * n[1] + t[2] * n[2]); }

bool encodable(const core::Vec3f& n) {
  const float len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  return len2 > 0.f && std::isfinite(len2);
}

}  // namespace

uint16_t encode_normal_reference(const core::Vec3f& n) {
  if (!encodable(n)) return 0;
  // Brute force over the decoded table: exact, and the fold to the stored
  // hemisphere (§3.1 "the sign is not stored") is the |dot| below.
  const auto& table = core::normal_table();
  uint16_t best = 0;
  float best_dot = -1.f;
  for (int c = 0; c < 2048; ++c) {
    const float d = score(table[c], n);
    if (d > best_dot) {
      best_dot = d;
      best = uint16_t(c);
    }
  }
  return best;
}

uint16_t encode_normal(const core::Vec3f& n) {
  if (!encodable(n)) return 0;
  // The reference's answer is the lowest code with the largest score. Only codes
  // within kReach of +n or -n can have it, so score just those, in any order,
  // with the reference's tie rule made explicit.
  const auto& table = core::normal_table();
  uint16_t best = 0;
  float best_dot = -1.f;
  auto consider = [&](int c) {
    const float d = score(table[c], n);
    if (d > best_dot || (d == best_dot && c < best)) {
      best_dot = d;
      best = uint16_t(c);
    }
  };
  const double x = n[0], y = n[1], z = n[2];
  const double rxy = std::hypot(x, y);
  const double theta = std::atan2(rxy, z);  // of +n, in [0, π]
  const double sin_n = rxy / std::hypot(rxy, z);
  double phi = std::atan2(-y, x);  // table azimuth: y = −sin φ · sin θ
  const double chord = 2 * std::sin(kReach / 2);
  for (int sign = 0; sign < 2; ++sign) {
    const double th = sign ? kPi - theta : theta;
    const double ph = sign ? phi + kPi : phi;
    // Rows: the polar angle difference alone bounds the angle between two directions.
    const int r_lo = std::max(0, int(std::ceil((th - kReach) / kPolar)));
    const int r_hi = std::min(23, int(std::floor((th + kReach) / kPolar)));
    for (int r = r_lo; r <= r_hi; ++r) {
      if (r == 0) { consider(0); continue; }
      // Row r holds codes 89r − a1 for azimuth index a1 = 0..88 (a1 = 0 and 88 are both φ = 0).
      // Azimuth: |u − v|² ≥ 4 sinθu sinθv sin²(Δφ/2), so Δφ ≤ 2 asin(chord / (2 √(sinθu sinθv))).
      const double ss = std::sin(r * kPolar) * sin_n;
      const double h = ss > 0 ? chord / (2 * std::sqrt(ss)) : 2;
      const double dphi = h < 1 ? 2 * std::asin(h) : kPi;
      const int a_lo = int(std::floor((ph - dphi) / kAzimuth)), a_hi = int(std::ceil((ph + dphi) / kAzimuth));
      if (a_hi - a_lo + 1 >= 88) {
        for (int a1 = 0; a1 <= 88; ++a1) consider(89 * r - a1);
        continue;
      }
      for (int a = a_lo; a <= a_hi; ++a) {
        const int a1 = ((a % 88) + 88) % 88;
        consider(89 * r - a1);
        if (a1 == 0) consider(89 * r - 88);
      }
    }
  }
  return best;
}

}  // namespace cvrsplat::import
