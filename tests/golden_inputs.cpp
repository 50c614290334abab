#include "tests/golden_inputs.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "import/vox_import.h"

namespace cvrsplat::test {
namespace {

using import::Rgb8;
using import::VoxModel;
using import::VoxScene;

// A model of size s filled where colour(x, y, z) is non-zero.
import::VoxModel solid(int sx, int sy, int sz, const std::function<int(int, int, int)>& colour) {
  import::VoxModel m{sx, sy, sz, {}};
  for (int z = 0; z < sz; ++z)
    for (int y = 0; y < sy; ++y)
      for (int x = 0; x < sx; ++x)
        if (int c = colour(x, y, z); c > 0) m.voxels.push_back({uint8_t(x), uint8_t(y), uint8_t(z), uint8_t(c)});
  return m;
}

import::VoxScene scene_of(std::vector<import::VoxModel> models, std::vector<import::VoxInstance> instances = {}) {
  import::VoxScene s;
  s.version = 150;
  s.models = std::move(models);
  s.palette = import::vox_default_palette();
  s.has_rgba = true;
  s.palette[1] = import::Rgb8{176, 176, 176};  // light grey
  s.palette[2] = import::Rgb8{230, 120, 30};   // orange
  s.palette[3] = import::Rgb8{40, 90, 200};    // blue
  s.palette[4] = import::Rgb8{60, 160, 70};    // green
  s.palette[5] = import::Rgb8{200, 40, 40};    // red
  s.instances = std::move(instances);
  if (s.instances.empty())
    for (size_t i = 0; i < s.models.size(); ++i) s.instances.push_back({int(i), {1, 0, 0, 0, 1, 0, 0, 0, 1}, {}, {}});
  return s;
}

core::Model build(const import::VoxScene& scene, const std::string& name, float upp, int lods = 1) {
  import::VoxImportOptions o;
  o.name = name;
  o.units_per_voxel = upp;
  o.lods = lods;
  auto m = import::model_from_vox(scene, o);
  if (!m) throw std::runtime_error(m.error().to_string());
  return std::move(m.value());
}

int ball(int x, int y, int z, double c, double r) {
  const double dx = x - c, dy = y - c, dz = z - c;
  return dx * dx + dy * dy + dz * dz <= r * r;
}

}  // namespace

std::vector<GoldenInput> golden_inputs() {
  std::vector<GoldenInput> out;
  // 16³ cube: grey, orange top, blue on the .vox −y face (which faces the camera).
  out.push_back({"cube.cvr", "16x16x16 solid cube shell, 1 object, plain chain",
                 build(scene_of({solid(16, 16, 16, [](int, int y, int z) { return z == 15 ? 2 : y == 0 ? 3 : 1; })}),
                       "cube", 12.5f)});
  // Sphere of radius 12 with latitude bands.
  out.push_back({"sphere.cvr", "sphere of radius 12, latitude bands, 1 object",
                 build(scene_of({solid(25, 25, 25, [](int x, int y, int z) {
                         return ball(x, y, z, 12, 12.4) ? (z / 5) % 2 ? 4 : 1 : 0;
                       })}),
                       "sphere", 8.f)});
  // Separate pieces force jump groups: five cubes of growing size, a thin ring.
  out.push_back({"islands.cvr", "five separate cubes and a ring: jump groups, longest last",
                 build(scene_of({solid(48, 20, 12, [](int x, int y, int z) {
                         for (int k = 0; k < 5; ++k) {
                           const int x0 = k * 9, s = 2 + k;
                           if (x >= x0 && x < x0 + s && y < s && z < s) return 1 + k;
                         }
                         const double dx = x - 24, dy = y - 14;
                         const double r = std::sqrt(dx * dx + dy * dy);
                         return z == 6 && r >= 4.5 && r < 5.5 ? 2 : 0;
                       })}),
                       "islands", 4.f)});
  // A 5-level LOD chain, upp x1.3 per level.
  out.push_back({"sphere_lods.cvr", "sphere of radius 20 with a 5-level LOD chain (upp 5 x 1.3^k)",
                 build(scene_of({solid(41, 41, 41, [](int x, int y, int z) {
                         return ball(x, y, z, 20, 20.4) ? z < 20 ? 3 : 2 : 0;
                       })}),
                       "sphere_lods", 5.f, 5)});
  // Three objects placed by translations: a hull, a turret turning 45° per
  // frame and a shell that is hidden (flag 0x80) in frames 0–3, then flies.
  {
    std::vector<import::VoxModel> parts = {
        solid(20, 28, 6, [](int, int y, int) { return y < 3 ? 3 : 1; }),
        solid(10, 10, 6, [](int x, int y, int z) { return (y < 2 && x >= 4 && x < 6 && z >= 2 && z < 4) ? 5 : 4; }),
        solid(2, 6, 2, [](int, int, int) { return 2; }),
    };
    std::vector<import::VoxInstance> inst = {
        {0, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 3}, "hull"},
        {1, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 9}, "turret"},
        {2, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, -10, 10}, "shell"},
    };
    core::Model m = build(scene_of(std::move(parts), std::move(inst)), "turret", 6.f);
    const uint32_t frames = 8;
    m.frames = frames;
    for (size_t o = 0; o < m.objects.size(); ++o) {
      core::Animation& a = m.objects[o].anim;
      a.flags.assign(frames, 0);
      a.location.assign(frames, core::Vec3f{0, 0, 0});
      a.matrix.assign(frames, core::Mat3f{1, 0, 0, 0, 1, 0, 0, 0, 1});
      for (uint32_t f = 0; f < frames; ++f) {
        if (o == 1) {  // turret: Rz(45° · f), row-major, about the scene origin
          const float c = std::cos(float(f) * 0.7853982f), s = std::sin(float(f) * 0.7853982f);
          a.matrix[f] = core::Mat3f{c, -s, 0, s, c, 0, 0, 0, 1};
        }
        if (o == 2) {  // shell: hidden, then 60 scene units further along +c1 each frame
          a.flags[f] = f < 4 ? 0x80 : 0;
          a.location[f] = core::Vec3f{0, f < 4 ? 0.f : 60.f * float(f - 3), 0};
        }
      }
    }
    out.push_back({"turret.cvr", "3 objects (hull, turret, shell), 8 frames: turret turns, shell hidden in 0-3",
                   std::move(m)});
  }
  return out;
}

}  // namespace cvrsplat::test
