#include "import/voxel_normals.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>

namespace cvrsplat::import {
namespace {

struct Offset { int dx, dy, dz; double ux, uy, uz; };

std::vector<Offset> ball(int r) {
  std::vector<Offset> out;
  for (int dz = -r; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int d2 = dx * dx + dy * dy + dz * dz;
        if (d2 == 0 || d2 > r * r) continue;
        const double len = std::sqrt(double(d2));
        out.push_back({dx, dy, dz, dx / len, dy / len, dz / len});
      }
  return out;
}

// Principal eigenvector of a symmetric 3x3 matrix by power iteration.
std::array<double, 3> principal_axis(const double m[3][3]) {
  // Start from the column of the largest diagonal entry: never orthogonal to the answer's
  // dominant direction for scatter matrices of real neighbourhoods.
  int a = 0;
  for (int i = 1; i < 3; ++i) if (m[i][i] > m[a][a]) a = i;
  std::array<double, 3> v{m[0][a], m[1][a], m[2][a]};
  // Each step is a fixed function of v, so once v repeats an earlier value
  // (period 1 or 2: converged to the last bit, or alternating between two
  // roundings) the rest of the 64 steps is known without running them.
  std::array<double, 3> back1{}, back2{};  // v one and two steps ago
  for (int it = 0; it < 64; ++it) {
    std::array<double, 3> w{};
    for (int i = 0; i < 3; ++i) w[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    const double len = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (len == 0) break;
    back2 = back1;
    back1 = v;
    for (int i = 0; i < 3; ++i) v[i] = w[i] / len;
    const int left = 63 - it;  // steps still to run after this one
    auto same = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {  // by bits: zeros' signs count
      auto b = [](double f) { return std::bit_cast<uint64_t>(f); };
      return ((b(x[0]) ^ b(y[0])) | (b(x[1]) ^ b(y[1])) | (b(x[2]) ^ b(y[2]))) == 0;
    };
    if (same(v, back1)) break;
    if (it >= 1 && same(v, back2)) return left % 2 ? back1 : v;
  }
  return v;
}

// The normal from the offsets that HIT (in offset order): their unit directions'
// sum, or the principal axis of their scatter where the sum nearly cancels;
// normalised and snapped to 2^-20 (see the header).
template <class Hit>
core::Vec3f normal_of(const std::vector<Offset>& offsets, Hit hit) {
  double n[3] = {0, 0, 0};
  int count = 0;
  for (size_t k = 0; k < offsets.size(); ++k) {
    if (!hit(k)) continue;
    n[0] += offsets[k].ux;
    n[1] += offsets[k].uy;
    n[2] += offsets[k].uz;
    ++count;
  }
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len < 0.2 * count) {
    // The scatter matrix only here: the same cells in the same order as the sum.
    double scatter[3][3] = {};
    for (size_t k = 0; k < offsets.size(); ++k) {
      if (!hit(k)) continue;
      const double u[3] = {offsets[k].ux, offsets[k].uy, offsets[k].uz};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) scatter[a][b] += u[a] * u[b];
    }
    const auto axis = principal_axis(scatter);
    for (int a = 0; a < 3; ++a) n[a] = axis[a];
  }
  const double l2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  core::Vec3f nf{0, 0, 1};
  if (l2 > 0)
    for (int a = 0; a < 3; ++a) nf[a] = float(std::round(n[a] / l2 * 1048576.0) / 1048576.0);
  return nf;
}

// Which offsets of a ball of radius <= 3 (at most 122) hit, one bit each.
using Mask = std::array<uint64_t, 2>;
struct MaskHash {
  size_t operator()(const Mask& m) const { return std::hash<uint64_t>{}(m[0] * 0x9E3779B97F4A7C15ull ^ m[1]); }
};

}  // namespace

std::vector<SurfaceVoxel> surface_voxels(const VoxelGrid& g, int radius) {
  radius = std::max(radius, 0);  // the padding below must be at least one cell
  // Padded grid: 0 = empty, 1 = filled, 2 = outside (flood-filled).
  const int p = radius + 1;
  const int px = g.sx + 2 * p, py = g.sy + 2 * p, pz = g.sz + 2 * p;
  auto idx = [&](int x, int y, int z) { return (size_t(z) * py + y) * px + x; };
  // The padding (at least one cell thick) is empty and connected, so all of it is
  // outside: it starts as 2, and the 6-connected fill only runs through the grid
  // itself, from its empty cells on the faces. That marks the same cells as a fill
  // from the corner of the padded box, in O(grid) rather than O(padded box).
  std::vector<uint8_t> cell(size_t(px) * py * pz, 2);
  for (int z = 0; z < g.sz; ++z)
    for (int y = 0; y < g.sy; ++y) {
      const uint8_t* row = g.filled.data() + (size_t(z) * g.sy + y) * g.sx;
      uint8_t* to = cell.data() + idx(p, y + p, z + p);
      for (int x = 0; x < g.sx; ++x) to[x] = row[x] != 0;
    }
  const ptrdiff_t sy_step = px, sz_step = ptrdiff_t(px) * py;
  std::vector<size_t> stack;
  auto reach = [&](size_t j) {
    if (cell[j] == 0) { cell[j] = 2; stack.push_back(j); }
  };
  for (int z = 0; z < g.sz; ++z)
    for (int y = 0; y < g.sy; ++y) {
      const bool face = z == 0 || y == 0 || z == g.sz - 1 || y == g.sy - 1;
      if (face) {
        for (int x = 0; x < g.sx; ++x) reach(idx(x + p, y + p, z + p));
      } else {
        reach(idx(p, y + p, z + p));
        reach(idx(g.sx - 1 + p, y + p, z + p));
      }
    }
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    // Neighbours of a grid cell are in the padded box; padding cells are already 2.
    reach(i - 1);
    reach(i + 1);
    reach(i - sy_step);
    reach(i + sy_step);
    reach(i - sz_step);
    reach(i + sz_step);
  }
  const std::vector<Offset> offsets = ball(radius);
  // Offsets as index steps in the padded grid (p > radius keeps them inside it).
  std::vector<ptrdiff_t> step(offsets.size());
  for (size_t k = 0; k < offsets.size(); ++k)
    step[k] = (ptrdiff_t(offsets[k].dz) * py + offsets[k].dy) * px + offsets[k].dx;
  std::unordered_map<Mask, core::Vec3f, MaskHash> memo;
  std::vector<SurfaceVoxel> out;
  for (int z = 0; z < g.sz; ++z)
    for (int y = 0; y < g.sy; ++y)
      for (int x = 0; x < g.sx; ++x) {
        // In the padded grid a cell is filled iff it is 1, and the grid's outside is never 1:
        // the same tests as g.at() without its bounds checks.
        const size_t c = idx(x + p, y + p, z + p);
        const uint8_t* at = cell.data() + c;
        if (at[0] != 1) continue;
        if (at[-1] == 1 && at[1] == 1 && at[-sy_step] == 1 && at[sy_step] == 1 && at[-sz_step] == 1 &&
            at[sz_step] == 1)
          continue;
        // The outside cells within the radius, else the cavity cells.
        core::Vec3f nf;
        if (offsets.size() <= 128) {
          // The normal is a function of which offsets hit alone: memoised by that mask.
          // Cells hold 0, 1 or 2; the bit is looked up, not compared (the fuzz build
          // traces every integer compare with a call, and this is the inner loop).
          auto mask_of = [&](uint8_t want) {
            const uint64_t bit[3] = {want == 0, want == 1, want == 2};
            Mask m{};
            size_t k = 0;
            for (const ptrdiff_t st : step) {
              m[k / 64] |= bit[at[st]] << (k % 64);
              ++k;
            }
            return m;
          };
          Mask mask = mask_of(2);
          if (mask == Mask{}) mask = mask_of(0);
          auto [it, fresh] = memo.try_emplace(mask);
          if (fresh) it->second = normal_of(offsets, [&](size_t k) { return (mask[k / 64] >> (k % 64) & 1) != 0; });
          nf = it->second;
        } else {
          uint8_t want = 2;
          auto hit = [&](size_t k) { return at[step[k]] == want; };
          bool any = false;
          for (size_t k = 0; k < offsets.size() && !any; ++k) any = hit(k);
          if (!any) want = 0;
          nf = normal_of(offsets, hit);
        }
        out.push_back({x, y, z, nf});
      }
  return out;
}

}  // namespace cvrsplat::import
