#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/model.h"

namespace cvrsplat::core {

void Voxels::reserve(size_t n) {
  x.reserve(n); y.reserve(n); z.reserve(n);
  normal.reserve(n); colour.reserve(n); dir.reserve(n);
}

void Voxels::resize(size_t n) {
  x.resize(n); y.resize(n); z.resize(n);
  normal.resize(n); colour.resize(n); dir.resize(n);
}

void Voxels::clear() {
  x.clear(); y.clear(); z.clear();
  normal.clear(); colour.clear(); dir.clear();
}

bool LodBlock::fills_bbox() const {
  if (voxels.size() == 0) return bbox_extent[0] == 0 && bbox_extent[1] == 0 && bbox_extent[2] == 0;
  const PodArray<int16_t>* axes[3] = {&voxels.x, &voxels.y, &voxels.z};
  for (int a = 0; a < 3; ++a) {
    auto [lo, hi] = std::minmax_element(axes[a]->begin(), axes[a]->end());
    if (*lo != bbox_min[a] || int(*hi) != int(bbox_min[a]) + int(bbox_extent[a]) - 1) return false;
  }
  return true;
}

size_t LodBlock::chains_drawn_by_engine() const {
  if (!jump_groups()) return chains.size();
  uint64_t sum = 0;
  size_t n = 0;
  while (n < chains.size() && sum < declared_count) sum += chains[n++].entries;
  return n;
}

// §2: the 27 neighbours minus the centre, in file order (c0, c1, c2).
const std::array<Step, 26>& direction_steps() {
  static const std::array<Step, 26> table = [] {
    std::array<Step, 26> t{};
    for (int d = 0; d < 26; ++d) {
      const int dd = d < 13 ? d : d + 1;
      t[d] = Step{int8_t(dd / 9 - 1), int8_t((dd / 3) % 3 - 1), int8_t(dd % 3 - 1)};
    }
    return t;
  }();
  return table;
}

// §3.1 with the corrected axes: c0 = cos φ sin θ, c1 = −sin φ sin θ, c2 = cos θ.
const std::array<Vec3f, 2048>& normal_table() {
  static const std::array<Vec3f, 2048> table = [] {
    std::array<Vec3f, 2048> t{};
    const double pi = std::numbers::pi;
    for (int n = 0; n < 2048; ++n) {
      const int m = n + 88;
      const int a2 = m / 89;
      const int a1 = 88 - m % 89;
      const double theta = a2 * (pi / 2) / 23;
      const double phi = a1 * 2 * pi / 88;
      t[n] = Vec3f{float(std::cos(phi) * std::sin(theta)), float(-std::sin(phi) * std::sin(theta)),
                   float(std::cos(theta))};
    }
    return t;
  }();
  return table;
}

}  // namespace cvrsplat::core
