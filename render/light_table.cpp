#include "render/light_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <numbers>
#include <vector>

namespace cvrsplat::render {

namespace {

// engine-render §1.3: the closed form reproduces every reachable entry
// (j = 0..2136) of the game's table; j = 2137..2139 is zero padding. Entry
// (r, j) with q = j + 88, B = min(q / 89, 23), t = q % 89 is the level of
// c = sin(B·S)·cos(2πt/89)·sin(r·S) + cos(B·S)·cos(r·S).
constexpr double kPi = std::numbers::pi;
constexpr double kStep = (kPi / 2) / 23;  // S

struct Column {
  int B, t;
};
Column column(int j) { return {std::min((j + 88) / 89, 23), (j + 88) % 89}; }

uint8_t level_of(double c) {
  const double alpha = std::acos(std::min(std::fabs(c), 1.0));
  const double level = std::floor(23 - alpha / kStep + 0.5);
  return uint8_t(std::clamp(level, 0.0, 23.0));
}

// The factors of c depend on r, B or t alone, so the table is built from 24 + 89
// sines and cosines instead of three per entry (a one-view render spent ~3.5 ms
// building it). Same expression, same order, same doubles as light_table_entry:
// test_render checks every entry.
struct Trig {
  std::array<double, kLtRows> sin_s{}, cos_s{};  // sin(k·S), cos(k·S), k = 0..23
  std::array<double, 89> cos_t{};                // cos(t·2π/89)
  Trig() {
    for (int k = 0; k < kLtRows; ++k) sin_s[k] = std::sin(k * kStep), cos_s[k] = std::cos(k * kStep);
    for (int t = 0; t < 89; ++t) cos_t[t] = std::cos(t * 2 * kPi / 89);
  }
  uint8_t entry(int r, int j) const {
    const Column k = column(j);
    return level_of(sin_s[k.B] * cos_t[k.t] * sin_s[r] + cos_s[k.B] * cos_s[r]);
  }
};

}  // namespace

uint8_t light_table_entry(int r, int j) {
  if (r < 0 || r >= kLtRows || j < 0 || j >= 2137) return 0;
  const Column k = column(j);
  return level_of(std::sin(k.B * kStep) * std::cos(k.t * 2 * kPi / 89) * std::sin(r * kStep) +
                  std::cos(k.B * kStep) * std::cos(r * kStep));
}

namespace {

// Rows are built on first use: a one-view render reads one to three of the 24 (one per
// object light), and the whole table's 51 k arccosines were ~5 % of such a run's CPU.
// Zero-initialised storage, so the padding columns and the 4 trailing bytes stay 0.
alignas(64) uint8_t g_table[size_t(kLtRows) * kLtCols + 4];
std::once_flag g_row_built[kLtRows];

void build_row(int r) {
  static const Trig trig;
  for (int j = 0; j < 2137; ++j) g_table[size_t(r) * kLtCols + j] = trig.entry(r, j);
}

}  // namespace

const uint8_t* light_table_row(int r) {
  std::call_once(g_row_built[r], build_row, r);
  return g_table + size_t(r) * kLtCols;
}

const uint8_t* light_table() {
  for (int r = 0; r < kLtRows; ++r) light_table_row(r);
  return g_table;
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
