// cvrsplat::render — internal: the per-voxel plot shared by both kernels.
//
// One plot = the footprint of one voxel at destination pixel (px, py) with
// depth z, palette index and colour, each pixel depth-tested strictly
// (engine-render §2). The footprint and the edge rule are the game's clipped
// loop (engine-render §3, engine-details §7): a 1×1 voxel is never drawn in
// the last column or row; a 2×2 block on the right or bottom edge moves one
// pixel inward; the four pixels go in row order.
#pragma once

#include <cstdint>

#include "render/splat.h"

namespace cvrsplat::render::detail {

enum class Foot { small, block, cover };

struct Plotter {
  const SplatTarget& t;
  ClipCounts& counts;
  int cover_hx = 0, cover_hy = 0;  // cover footprint half sizes, 24.8

  inline bool pixel(int x, int y, uint16_t z, uint8_t index, uint16_t rgb) const {
    uint16_t& d = t.depth[y * t.depth_stride + x];
    if (z >= d) return false;  // strictly nearer only: ties keep the first voxel
    d = z;
    t.index[y * t.index_stride + x] = index;
    if (t.rgb555) t.rgb555[y * t.rgb555_stride + x] = rgb;
    return true;
  }

  // X, Y are the 24.8 destination positions (for cover), px = X >> 8.
  template <Foot F>
  inline void plot(int32_t X, int32_t Y, uint16_t z, uint8_t index, uint16_t rgb) {
    const int px = X >> 8, py = Y >> 8;
    ++counts.voxels;
    if constexpr (F == Foot::small) {
      if (unsigned(px) < unsigned(t.width - 1) && unsigned(py) < unsigned(t.height - 1))
        pixel(px, py, z, index, rgb);
      else
        ++counts.clipped;
    } else if constexpr (F == Foot::block) {
      if (unsigned(px) < unsigned(t.width - 1) && unsigned(py) < unsigned(t.height - 1)) {
        pixel(px, py, z, index, rgb);
        pixel(px + 1, py, z, index, rgb);
        pixel(px, py + 1, z, index, rgb);
        pixel(px + 1, py + 1, z, index, rgb);
        return;
      }
      ++counts.clipped;
      if (px < -1 || px > t.width - 1 || py < -1 || py > t.height - 1) return;
      const int x0 = px == t.width - 1 ? px - 1 : px;  // moved inward
      const int y0 = py == t.height - 1 ? py - 1 : py;
      for (int y = y0; y <= y0 + 1; ++y)
        for (int x = x0; x <= x0 + 1; ++x)
          if (x >= 0 && y >= 0 && x < t.width && y < t.height) pixel(x, y, z, index, rgb);
    } else {
      const int x0 = (X - cover_hx) >> 8, x1 = (X + cover_hx) >> 8;
      const int y0 = (Y - cover_hy) >> 8, y1 = (Y + cover_hy) >> 8;
      if (x0 < 0 || y0 < 0 || x1 >= t.width || y1 >= t.height) ++counts.clipped;
      for (int y = y0 < 0 ? 0 : y0; y <= y1 && y < t.height; ++y)
        for (int x = x0 < 0 ? 0 : x0; x <= x1 && x < t.width; ++x) pixel(x, y, z, index, rgb);
    }
  }
};

inline Foot foot_of(const PreparedView& v, const PreparedObject& o) {
  if (v.splat == SplatMode::cover) return Foot::cover;
  return o.small ? Foot::small : Foot::block;
}

inline int cover_half_fixed(float half_px) { return int(half_px * 256.0f + 0.5f); }

}  // namespace cvrsplat::render::detail
