#include "core/voxel_normals.h"

#include <cmath>

namespace cvrsplat::core {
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
  for (int it = 0; it < 64; ++it) {
    std::array<double, 3> w{};
    for (int i = 0; i < 3; ++i) w[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    const double len = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (len == 0) break;
    for (int i = 0; i < 3; ++i) v[i] = w[i] / len;
  }
  return v;
}

}  // namespace

std::vector<SurfaceVoxel> surface_voxels(const VoxelGrid& g, int radius) {
  // Padded grid: 0 = empty, 1 = filled, 2 = outside (flood-filled).
  const int p = radius + 1;
  const int px = g.sx + 2 * p, py = g.sy + 2 * p, pz = g.sz + 2 * p;
  auto idx = [&](int x, int y, int z) { return (size_t(z) * py + y) * px + x; };
  std::vector<uint8_t> cell(size_t(px) * py * pz, 0);
  for (int z = 0; z < g.sz; ++z)
    for (int y = 0; y < g.sy; ++y)
      for (int x = 0; x < g.sx; ++x)
        if (g.at(x, y, z)) cell[idx(x + p, y + p, z + p)] = 1;
  std::vector<size_t> stack{0};
  cell[0] = 2;
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    const int x = int(i % px), y = int(i / px % py), z = int(i / (size_t(px) * py));
    const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z}, {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
    for (const auto& n : nb) {
      if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= px || n[1] >= py || n[2] >= pz) continue;
      const size_t j = idx(n[0], n[1], n[2]);
      if (cell[j] == 0) { cell[j] = 2; stack.push_back(j); }
    }
  }
  const std::vector<Offset> offsets = ball(radius);
  std::vector<SurfaceVoxel> out;
  for (int z = 0; z < g.sz; ++z)
    for (int y = 0; y < g.sy; ++y)
      for (int x = 0; x < g.sx; ++x) {
        if (!g.at(x, y, z)) continue;
        if (g.at(x - 1, y, z) && g.at(x + 1, y, z) && g.at(x, y - 1, z) && g.at(x, y + 1, z) &&
            g.at(x, y, z - 1) && g.at(x, y, z + 1))
          continue;
        const size_t c = idx(x + p, y + p, z + p);
        double sum[3] = {0, 0, 0}, scatter[3][3] = {};
        int count = 0;
        for (uint8_t want : {uint8_t(2), uint8_t(0)}) {  // outside first, else cavity cells
          for (const Offset& o : offsets) {
            if (cell[c + (ptrdiff_t(o.dz) * py + o.dy) * px + o.dx] != want) continue;
            const double u[3] = {o.ux, o.uy, o.uz};
            for (int a = 0; a < 3; ++a) {
              sum[a] += u[a];
              for (int b = 0; b < 3; ++b) scatter[a][b] += u[a] * u[b];
            }
            ++count;
          }
          if (count > 0) break;
        }
        double n[3] = {sum[0], sum[1], sum[2]};
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len < 0.2 * count) {
          const auto axis = principal_axis(scatter);
          for (int a = 0; a < 3; ++a) n[a] = axis[a];
        }
        const double l2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        Vec3f nf{0, 0, 1};
        if (l2 > 0)
          for (int a = 0; a < 3; ++a) nf[a] = float(std::round(n[a] / l2 * 1048576.0) / 1048576.0);
        out.push_back({x, y, z, nf});
      }
  return out;
}

}  // namespace cvrsplat::core
