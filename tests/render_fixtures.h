// Hand-built models for the renderer tests: plain core::Model values, built
// in memory so that every voxel's position, normal and colour is known.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "core/model.h"

namespace cvrsplat::test {

// Direction code of the step (dx, dy, dz) in {−1, 0, 1}³ minus the centre (cvr-format §2).
inline int dir_of(int dx, int dy, int dz) {
  const int dd = (dx + 1) * 9 + (dy + 1) * 3 + (dz + 1);
  return dd < 13 ? dd : dd - 1;
}

// A model with a distinct palette and shade table: shade[l][c] = (l·10 + c) & 0xff.
inline core::Model base_model(int frames = 1) {
  core::Model m;
  m.frames = uint32_t(frames);
  for (int i = 0; i < 256; ++i) m.palette[i] = {uint8_t(i), uint8_t(255 - i), uint8_t(i ^ 0x55)};
  for (int l = 0; l < core::kLevels; ++l)
    for (int c = 0; c < core::kColours; ++c) m.shade[l * 256 + c] = uint8_t((l * 10 + c) & 0xff);
  return m;
}

struct FixtureVoxel {
  int x, y, z, normal, colour;
};

// One object whose single LOD draws each voxel as its own jump group (start =
// voxel − (1,1,1), one step of direction (+1,+1,+1)), identity animation.
inline core::Object voxel_object(const std::vector<FixtureVoxel>& voxels, float upp, int frames = 1) {
  core::Object o;
  o.name = "fixture";
  core::LodBlock b;
  b.flags = core::kFlagJumpGroups;
  b.units_per_voxel = upp;
  b.declared_count = uint32_t(voxels.size());
  const int d = dir_of(1, 1, 1);
  for (const auto& v : voxels) {
    core::Chain c;
    c.start = {int16_t(v.x - 1), int16_t(v.y - 1), int16_t(v.z - 1)};
    c.origin = c.start;
    c.entries = 1;
    c.first = uint32_t(b.voxels.size());
    c.count = 1;
    b.chains.push_back(c);
    b.voxels.x.push_back(int16_t(v.x));
    b.voxels.y.push_back(int16_t(v.y));
    b.voxels.z.push_back(int16_t(v.z));
    b.voxels.normal.push_back(uint16_t(v.normal));
    b.voxels.colour.push_back(uint8_t(v.colour));
    b.voxels.dir.push_back(uint8_t(d));
  }
  o.lods.push_back(std::move(b));
  o.has_animation = true;
  o.anim.flags.assign(size_t(frames), 0);
  o.anim.location.assign(size_t(frames), core::Vec3f{0, 0, 0});
  o.anim.matrix.assign(size_t(frames), core::Mat3f{1, 0, 0, 0, 1, 0, 0, 0, 1});
  return o;
}

// The surface of a solid ball of radius R (voxels) about the origin, hollow
// as the game's models are (cvr-format §2): the ball's voxels that have a
// face neighbour outside it.
inline std::vector<FixtureVoxel> ball_shell(int r) {
  const auto in = [r](int x, int y, int z) { return x * x + y * y + z * z <= r * r; };
  std::vector<FixtureVoxel> v;
  for (int x = -r; x <= r; ++x)
    for (int y = -r; y <= r; ++y)
      for (int z = -r; z <= r; ++z)
        if (in(x, y, z) && !(in(x + 1, y, z) && in(x - 1, y, z) && in(x, y + 1, z) &&
                             in(x, y - 1, z) && in(x, y, z + 1) && in(x, y, z - 1)))
          v.push_back({x, y, z, 0, 1});
  return v;
}

}  // namespace cvrsplat::test
