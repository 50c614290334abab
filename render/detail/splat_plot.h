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

// Holds copies of the target's pointers and sizes, so that the byte stores
// (which may alias anything) do not force them to be reloaded per voxel.
struct Plotter {
  uint8_t* const index;
  uint16_t* const depth;
  uint16_t* const rgb555;
  const ptrdiff_t is, ds, rs;
  const int width, height;
  uint64_t clipped = 0;
  int cover_hx = 0, cover_hy = 0;  // cover footprint half sizes, 24.8

  explicit Plotter(const SplatTarget& t)
      : index(t.index), depth(t.depth), rgb555(t.rgb555), is(t.index_stride),
        ds(t.depth_stride), rs(t.rgb555_stride), width(t.width), height(t.height) {}

  // Strictly nearer only: ties keep the first voxel (engine-render §2).
  // OFF is the pixel's element offset; index, depth and X1R5G5B5 share it
  // when their strides are equal (shared_offsets()).
  inline void at(ptrdiff_t off, uint16_t z, uint8_t ix, uint16_t rgb) const {
    uint16_t& d = depth[off];
    if (z >= d) return;
    d = z;
    index[off] = ix;
    if (rgb555) rgb555[off] = rgb;
  }
  inline bool shared_offsets() const { return is == ds && (!rgb555 || rs == ds); }

  inline void pixel(int x, int y, uint16_t z, uint8_t ix, uint16_t rgb) const {
    uint16_t& d = depth[y * ds + x];
    if (z >= d) return;
    d = z;
    index[y * is + x] = ix;
    if (rgb555) rgb555[y * rs + x] = rgb;
  }

  // X, Y are the 24.8 destination positions (for cover), px = X >> 8.
  template <Foot F>
  inline void plot(int32_t X, int32_t Y, uint16_t z, uint8_t index, uint16_t rgb) {
    const int px = X >> 8, py = Y >> 8;
    if constexpr (F == Foot::small) {
      if (unsigned(px) < unsigned(width - 1) && unsigned(py) < unsigned(height - 1))
        pixel(px, py, z, index, rgb);
      else
        ++clipped;
    } else if constexpr (F == Foot::block) {
      if (unsigned(px) < unsigned(width - 1) && unsigned(py) < unsigned(height - 1)) {
        pixel(px, py, z, index, rgb);
        pixel(px + 1, py, z, index, rgb);
        pixel(px, py + 1, z, index, rgb);
        pixel(px + 1, py + 1, z, index, rgb);
        return;
      }
      ++clipped;
      if (px < -1 || px > width - 1 || py < -1 || py > height - 1) return;
      const int x0 = px == width - 1 ? px - 1 : px;  // moved inward
      const int y0 = py == height - 1 ? py - 1 : py;
      for (int y = y0; y <= y0 + 1; ++y)
        for (int x = x0; x <= x0 + 1; ++x)
          if (x >= 0 && y >= 0 && x < width && y < height) pixel(x, y, z, index, rgb);
    } else {
      // In 64 bits: X ± the half size must not overflow for any input.
      const int64_t x0 = (int64_t(X) - cover_hx) >> 8, x1 = (int64_t(X) + cover_hx) >> 8;
      const int64_t y0 = (int64_t(Y) - cover_hy) >> 8, y1 = (int64_t(Y) + cover_hy) >> 8;
      if (x0 < 0 || y0 < 0 || x1 >= width || y1 >= height) ++clipped;
      for (int64_t y = y0 < 0 ? 0 : y0; y <= y1 && y < height; ++y)
        for (int64_t x = x0 < 0 ? 0 : x0; x <= x1 && x < width; ++x)
          pixel(int(x), int(y), z, index, rgb);
    }
  }
};

inline Foot foot_of(const PreparedView& v, const PreparedObject& o) {
  if (v.splat == SplatMode::cover) return Foot::cover;
  return o.small ? Foot::small : Foot::block;
}

// Voxels the object plots (the kernels count them per object, not per voxel).
inline uint64_t voxels_of(const PreparedView& v, const PreparedObject& o) {
  uint64_t n = 0;
  for (uint32_t c = 0; c < o.chain_count; ++c) n += v.chains[o.first_chain + c].count;
  return n;
}

// Clamped so that absurd matrices from untrusted files stay defined.
inline int cover_half_fixed(float half_px) {
  const float v = half_px * 256.0f + 0.5f;
  return v >= 0 && v < 1048576.0f ? int(v) : (v >= 1048576.0f ? 1048576 : 0);
}

}  // namespace cvrsplat::render::detail
