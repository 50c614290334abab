#include "import/shade_palette.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "import/normal_code.h"

namespace cvrsplat::import {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kStep = (kPi / 2) / 23;  // one level = one polar step (engine-render §1.3)
constexpr double kAmbient = 0.08;         // light left on a face edge-on to the light
constexpr int kFirst = 10, kLast = 245, kFree = kLast - kFirst + 1;

using Lab = std::array<double, 3>;

double to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double to_srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055; }

// OKLab from linear sRGB (Björn Ottosson's matrices).
Lab oklab(const std::array<double, 3>& lin) {
  const double l = std::cbrt(0.4122214708 * lin[0] + 0.5363325363 * lin[1] + 0.0514459929 * lin[2]);
  const double m = std::cbrt(0.2119034982 * lin[0] + 0.6806995451 * lin[1] + 0.1073969566 * lin[2]);
  const double s = std::cbrt(0.0883024619 * lin[0] + 0.2817188376 * lin[1] + 0.6299787005 * lin[2]);
  return {0.2104542553 * l + 0.7936177850 * m - 0.0040720468 * s,
          1.9779984951 * l - 2.4285922050 * m + 0.4505937099 * s,
          0.0259040371 * l + 0.7827717662 * m - 0.8086757660 * s};
}
std::array<double, 3> linear_from_oklab(const Lab& c) {
  const double l = std::pow(c[0] + 0.3963377774 * c[1] + 0.2158037573 * c[2], 3);
  const double m = std::pow(c[0] - 0.1055613458 * c[1] - 0.0638541728 * c[2], 3);
  const double s = std::pow(c[0] - 0.0894841775 * c[1] - 1.2914855480 * c[2], 3);
  return {4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
          -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
          -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s};
}
// sRGB in 0..1 of a linear colour, clamped; rgb8 and rgb555 of the same colour share it.
std::array<double, 3> srgb(const std::array<double, 3>& lin) {
  return {to_srgb(std::clamp(lin[0], 0.0, 1.0)), to_srgb(std::clamp(lin[1], 0.0, 1.0)),
          to_srgb(std::clamp(lin[2], 0.0, 1.0))};
}
Rgb8 rgb8_of_srgb(const std::array<double, 3>& s) {
  Rgb8 out;
  for (int a = 0; a < 3; ++a) out[a] = uint8_t(std::lround(255 * s[a]));
  return out;
}
Rgb8 rgb8(const std::array<double, 3>& lin) { return rgb8_of_srgb(srgb(lin)); }
// to_linear(v / 255) for every 8-bit v: the same doubles, without a pow per channel.
const std::array<double, 256>& linear8() {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int v = 0; v < 256; ++v) t[v] = to_linear(v / 255.0);
    return t;
  }();
  return table;
}
std::array<double, 3> linear(const Rgb8& c) {
  const auto& t = linear8();
  return {t[c[0]], t[c[1]], t[c[2]]};
}
double dist2(const Lab& a, const Lab& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
}
uint16_t rgb555_of_srgb(const std::array<double, 3>& s) {
  uint16_t v = 0;
  for (int a = 0; a < 3; ++a) v = uint16_t(v << 5 | std::lround(31 * s[a]));
  return v;
}
uint16_t rgb555(const std::array<double, 3>& lin) { return rgb555_of_srgb(srgb(lin)); }

// oklab(linear(c)) memoised per 8-bit colour: the shaded levels of the input
// colours repeat many 8-bit colours (clamped highlights, dark levels).
class LabOf8 {
 public:
  const Lab& operator()(const Rgb8& c) {
    const uint32_t key = uint32_t(c[0]) << 16 | uint32_t(c[1]) << 8 | c[2];
    auto [it, fresh] = cache_.try_emplace(key);
    if (fresh) it->second = oklab(linear(c));
    return it->second;
  }

 private:
  std::unordered_map<uint32_t, Lab> cache_;
};

// Lambert factor of a level relative to the input colour's level.
double level_gain(int level, int at_input) {
  auto lit = [](int l) { return kAmbient + (1 - kAmbient) * std::cos((23 - l) * kStep); };
  return lit(level) / lit(at_input);
}

// The nearest centre, the lowest index among equally near ones (the answer
// of a plain scan), searched outward from c's L in the centres sorted by L: a
// centre whose L difference alone is beyond the best distance cannot win, and
// no centre farther along that side can either, so most are never measured.
class Nearest {
 public:
  explicit Nearest(const std::vector<Lab>& centres) : centres_(centres), order_(centres.size()) {
    for (uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
      return centres[a][0] < centres[b][0] || (centres[a][0] == centres[b][0] && a < b);
    });
    for (uint32_t i : order_) keys_.push_back(centres[i][0]);
  }
  size_t operator()(const Lab& c) const {
    size_t best = 0;
    double bd = 1e30;
    auto gap = [&](size_t k) { const double d = keys_[k] - c[0]; return d * d; };  // dist2's first term
    auto consider = [&](size_t k) {
      const uint32_t i = order_[k];
      const double d = dist2(centres_[i], c);
      if (d < bd || (d == bd && i < best)) { bd = d; best = i; }
    };
    size_t up = size_t(std::lower_bound(keys_.begin(), keys_.end(), c[0]) - keys_.begin());
    size_t down = up;  // next below is down - 1
    while (true) {
      const bool can_up = up < keys_.size() && gap(up) <= bd;
      const bool can_down = down > 0 && gap(down - 1) <= bd;
      if (!can_up && !can_down) break;
      if (can_up && (!can_down || gap(up) <= gap(down - 1))) consider(up++);
      else consider(--down);
    }
    return best;
  }

 private:
  const std::vector<Lab>& centres_;
  std::vector<uint32_t> order_;
  std::vector<double> keys_;
};

}  // namespace

int engine_level(int a2L, int a1L, uint16_t n) {
  const int q = n + 177 - a1L;  // j + 88 with j = n + 89 − a1L
  const int band = std::min(q / 89, 23);
  const int t = q % 89;
  const double c = std::sin(band * kStep) * std::cos(t * 2 * kPi / 89) * std::sin(a2L * kStep) +
                   std::cos(band * kStep) * std::cos(a2L * kStep);
  const double alpha = std::acos(std::min(1.0, std::fabs(c)));
  return int(std::floor(23 - alpha / kStep + 0.5));
}

std::array<int, 2> light_angles(const core::Vec3f& light) {
  double l[3] = {light[0], light[1], light[2]};
  if (l[2] < 0) for (double& c : l) c = -c;  // hemisphere fold
  const double theta = l[2] >= 1 ? 0 : std::acos(l[2]);
  double phi = std::atan2(l[1], l[0]);
  if (phi < 0) phi += 6.2831855;
  int a1 = int(phi * 14.164789 + 0.5);
  if (a1 == 89) a1 = 0;
  return {int(theta * 14.642254 + 0.5), a1};
}

int face_level() {
  const float k = float(1 / std::sqrt(3.0));
  const core::Vec3f light{-k, k, k};  // engine-render §1.1: the static 0x68b9c0
  const auto a = light_angles(light);
  return engine_level(a[0], a[1], encode_normal(light));
}

std::array<uint8_t, 256> build_shading(const std::array<Rgb8, 256>& colours,
                                       const std::array<uint32_t, 256>& weight, bool material,
                                       core::Model& model) {
  const int at_input = face_level();
  // Keep the most used colours (ties: lower index), then give them materials in index order.
  std::vector<int> used;
  for (int i = 0; i < 256; ++i) if (weight[i] > 0) used.push_back(i);
  std::stable_sort(used.begin(), used.end(), [&](int a, int b) { return weight[a] > weight[b]; });
  std::vector<int> kept(used.begin(), used.begin() + std::min<size_t>(used.size(), kFree));
  std::sort(kept.begin(), kept.end());
  if (kept.empty()) kept.push_back(0);

  // Each kept colour at each level: the OKLab target of its 8-bit colour, and its exact R5G5B5.
  const size_t nk = kept.size();
  LabOf8 lab_of;
  std::array<double, core::kLevels> gain;
  for (int l = 0; l < core::kLevels; ++l) gain[l] = level_gain(l, at_input);
  std::vector<uint16_t> exact(nk * core::kLevels);  // MATERIAL: R5G5B5 of the exact shaded colour
  std::vector<Lab> target_lab;
  std::vector<double> target_w;
  target_lab.reserve(nk * core::kLevels);
  target_w.reserve(nk * core::kLevels);
  for (size_t k = 0; k < nk; ++k) {
    const auto lin = linear(colours[kept[k]]);
    for (int l = 0; l < core::kLevels; ++l) {
      const double g = gain[l];
      const auto s = srgb({std::min(1.0, lin[0] * g), std::min(1.0, lin[1] * g), std::min(1.0, lin[2] * g)});
      target_lab.push_back(lab_of(rgb8_of_srgb(s)));
      target_w.push_back(std::max<uint32_t>(1, weight[kept[k]]));
      exact[k * core::kLevels + l] = rgb555_of_srgb(s);
    }
  }
  // Unique targets (by 8-bit colour) with summed weights.
  std::vector<std::pair<Lab, double>> uniq;
  {
    std::vector<size_t> idx(target_lab.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return target_lab[a] < target_lab[b]; });
    for (size_t i : idx) {
      if (!uniq.empty() && uniq.back().first == target_lab[i]) uniq.back().second += target_w[i];
      else uniq.emplace_back(target_lab[i], target_w[i]);
    }
  }
  std::vector<Lab> centres;
  size_t pinned = 0;
  if (uniq.size() <= size_t(kFree)) {
    for (const auto& u : uniq) centres.push_back(u.first);
  } else {
    if (nk * 2 <= size_t(kFree))  // the input colours themselves stay exact
      for (size_t k = 0; k < nk; ++k) centres.push_back(lab_of(colours[kept[k]]));
    pinned = centres.size();
    // Farthest-point seeding, weighted, then Lloyd iterations on the free centres.
    // d[i]: squared distance of target i to its nearest centre so far. One pass
    // per new centre updates d and finds the next one, the target with the
    // largest weighted d (the lowest index among equal ones). dist2's first term
    // alone is a lower bound of it (a sum of non-negative terms rounds to no less
    // than its first), so where it is not below d[i] the minimum stays d[i].
    std::vector<double> d(uniq.size(), 1e30);
    size_t far = 0;
    auto update = [&](const Lab& c) {
      // No integer compare in the loop (range-for, no index test): the fuzz build
      // traces each one with a call, and this loop is the importer's hottest.
      double far_wd = -1;  // every weighted d is >= 0, so target 0 is taken first
      size_t i = 0;
      double* di = d.data();
      for (const auto& [t, w] : uniq) {
        if ((t[0] - c[0]) * (t[0] - c[0]) < *di) *di = std::min(*di, dist2(t, c));
        const double wd = *di * w;
        if (wd > far_wd) { far_wd = wd; far = i; }
        ++di;
        ++i;
      }
    };
    for (const Lab& c : centres) update(c);
    if (centres.empty()) { centres.push_back(uniq[0].first); update(uniq[0].first); }
    while (centres.size() < size_t(kFree)) {
      centres.push_back(uniq[far].first);
      update(uniq[far].first);
    }
    std::vector<std::array<double, 4>> sum(centres.size());  // weighted Lab sum, weight
    std::vector<uint32_t> assigned(uniq.size()), before;
    for (int iter = 0; iter < 12; ++iter) {
      const Nearest nearest(centres);
      for (size_t u = 0; u < uniq.size(); ++u) assigned[u] = uint32_t(nearest(uniq[u].first));
      // The same assignment as the last pass gives the same centres again, and
      // so every later pass: the result of all 12 passes is already there.
      if (assigned == before) break;
      before = assigned;
      std::fill(sum.begin(), sum.end(), std::array<double, 4>{0, 0, 0, 0});
      for (size_t u = 0; u < uniq.size(); ++u) {
        const auto& [lab, w] = uniq[u];
        const size_t c = assigned[u];
        for (int a = 0; a < 3; ++a) sum[c][a] += w * lab[a];
        sum[c][3] += w;
      }
      for (size_t c = pinned; c < centres.size(); ++c)
        if (sum[c][3] > 0) centres[c] = {sum[c][0] / sum[c][3], sum[c][1] / sum[c][3], sum[c][2] / sum[c][3]};
    }
  }
  // Palette: reserved entries black (as the real files), free entries from the centres.
  model.palette = core::Model::PaletteTable{};
  model.first_index = kFirst;
  model.last_index = kLast;
  std::vector<Lab> pal_lab;
  for (size_t c = 0; c < centres.size(); ++c) {
    const Rgb8 rgb = rgb8(linear_from_oklab(centres[c]));
    model.palette[kFirst + c] = rgb;
    pal_lab.push_back(lab_of(rgb));
  }
  // Material indices: kept colours in order; dropped ones to the nearest kept.
  std::array<uint8_t, 256> mat{};
  mat.fill(kFirst);
  std::vector<Lab> kept_lab;
  for (size_t k = 0; k < nk; ++k) {
    mat[kept[k]] = uint8_t(kFirst + k);
    kept_lab.push_back(lab_of(colours[kept[k]]));
  }
  const Nearest nearest_kept(kept_lab);
  for (int i : used)
    if (!std::binary_search(kept.begin(), kept.end(), i))
      mat[i] = uint8_t(kFirst + nearest_kept(lab_of(colours[i])));
  // Shade table and MATERIAL; unused columns repeat the first material's shades.
  core::Material m;
  m.count = kFree;
  // Each kept colour's levels, and the unused columns' (those of kept colour
  // 0), are computed once: target_lab already holds their OKLab.
  const Nearest nearest_entry(pal_lab);
  std::vector<uint8_t> entry(nk * core::kLevels);
  std::array<uint16_t, core::kLevels> mapped{};
  for (size_t k = 0; k < nk; ++k)
    for (int l = 0; l < core::kLevels; ++l)
      entry[k * core::kLevels + l] = uint8_t(kFirst + nearest_entry(target_lab[k * core::kLevels + l]));
  for (int l = 0; l < core::kLevels; ++l) mapped[l] = rgb555(linear(model.palette[entry[l]]));
  for (int col = 0; col < core::kColours; ++col) {
    const bool real = col >= kFirst && size_t(col - kFirst) < nk;
    const size_t k = real ? size_t(col - kFirst) : 0;
    for (int l = 0; l < core::kLevels; ++l) {
      model.shade[l * core::kColours + col] = entry[k * core::kLevels + l];
      m.table[l * core::kColours + col] = real ? exact[k * core::kLevels + l] : mapped[l];
    }
  }
  if (material) model.material = m;
  else model.material.reset();
  return mat;
}

}  // namespace cvrsplat::import
