// cvrsplat::render — internal: the game's chain walk over a prepared object.
//
// walk_object visits every voxel of the object's drawn chains in stream
// order with its 24.8 destination position (X, Y), its 16-bit depth and its
// shade key level·256 + colour: start from the rounded chain start, add the
// integer step of the voxel's direction code, then visit (engine-details §2:
// move, then plot). The reference kernel plots each visit; the extent pass
// collects a bounding box.
#pragma once

#include <cstdint>

#include "render/detail/fixed_steps.h"
#include "render/prepare.h"

namespace cvrsplat::render::detail {

template <class Sink>
inline void walk_object(const PreparedView& v, const PreparedObject& o, Sink& sink) {
  const core::Voxels& vox = o.lod->voxels;
  const uint32_t ox = uint32_t(v.origin_x) * 256u, oy = uint32_t(v.origin_y) * 256u;
  Steps s;
  fixed_steps(o.mr, s);
  for (uint32_t c = 0; c < o.chain_count; ++c) {
    const ChainStart& cs = v.chains[o.first_chain + c];
    // Unsigned so that wrap-around is defined; the game's registers wrap too.
    uint32_t x = uint32_t(cs.x) + ox, y = uint32_t(cs.y) + oy, z = cs.z;
    for (uint32_t i = cs.first, end = cs.first + cs.count; i < end; ++i) {
      const uint8_t d = vox.dir[i];
      x += uint32_t(s.x[d]);
      y += uint32_t(s.y[d]);
      z += s.z[d];
      const unsigned key = unsigned(o.level_of_normal[vox.normal[i]]) * 256u + vox.colour[i];
      sink(int32_t(x), int32_t(y), uint16_t(z >> 16), key);
    }
  }
}

}  // namespace cvrsplat::render::detail
