// The Highway kernel, bit-identical to splat_view_scalar.
//
// Because every step is an exact integer sum of the rounded matrix Mr
// (engine-details §2), the position after any run of steps is the start
// plus Mr·(v − v_start) in the same wrapping 32-bit arithmetic, where v is
// the voxel's decoded position. So the walk needs no sequential sum: each
// block of voxels is computed a vector at a time from the last voxel of the
// previous block (position, depth accumulator, and the two table lookups
// level = row[n], index = table[level·256 + colour] as byte gathers), then
// plotted in stream order by the same plot code as the reference, because
// depth ties make the order part of the output.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/splat_hwy.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstdint>

#include "render/splat.h"
#include "render/splat_plot.h"

HWY_BEFORE_NAMESPACE();
namespace cvrsplat::render {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

constexpr uint32_t kBlock = 256;  // voxels computed before they are plotted

struct Block {
  alignas(64) int32_t x[kBlock];
  alignas(64) int32_t y[kBlock];
  alignas(64) uint32_t z[kBlock];  // full 16.16 accumulator
  alignas(64) int32_t index[kBlock];
  alignas(64) int32_t rgb[kBlock];
  alignas(64) int32_t off[kBlock];  // pixel offset when the footprint is inside, else −1
};

template <detail::Foot F>
void DrawObject(const PreparedView& v, const PreparedObject& o, detail::Plotter& p, Block& b) {
  const hn::ScalableTag<int32_t> d;
  const hn::Rebind<int16_t, decltype(d)> d16;
  const hn::Rebind<uint16_t, decltype(d)> du16;
  const hn::Rebind<uint8_t, decltype(d)> du8;
  const size_t N = hn::Lanes(d);
  const core::Voxels& vox = o.lod->voxels;
  const int32_t* level_row = reinterpret_cast<const int32_t*>(o.level_of_normal);
  const int32_t* colour_table = reinterpret_cast<const int32_t*>(o.colour_table);
  const int32_t* rgb_table = reinterpret_cast<const int32_t*>(o.rgb555_table);
  const uint32_t* mr = reinterpret_cast<const uint32_t*>(o.mr);
  const auto m0 = hn::Set(d, o.mr[0]), m1 = hn::Set(d, o.mr[1]), m2 = hn::Set(d, o.mr[2]);
  const auto m3 = hn::Set(d, o.mr[3]), m4 = hn::Set(d, o.mr[4]), m5 = hn::Set(d, o.mr[5]);
  const auto m6 = hn::Set(d, o.mr[6]), m7 = hn::Set(d, o.mr[7]), m8 = hn::Set(d, o.mr[8]);
  const auto low8 = hn::Set(d, 0xFF), low16 = hn::Set(d, 0xFFFF);
  const uint32_t ox = uint32_t(v.origin_x) * 256u, oy = uint32_t(v.origin_y) * 256u;
  // Footprints wholly inside the canvas (the same test for 1×1 and 2×2,
  // splat_plot.h) are plotted through a precomputed offset; the rest, and
  // every cover splat, through the full plot with the edge rule.
  const bool offsets = F != detail::Foot::cover && p.shared_offsets() &&
                       int64_t(p.ds) * (p.height + 1) < int64_t(INT32_MAX);
  const hn::RebindToUnsigned<decltype(d)> du;
  const auto wlim = hn::Set(du, uint32_t(p.width - 1)), hlim = hn::Set(du, uint32_t(p.height - 1));
  const auto vstride = hn::Set(d, int32_t(p.ds)), none = hn::Set(d, -1);

  for (uint32_t c = 0; c < o.chain_count; ++c) {
    const ChainStart& cs = v.chains[o.first_chain + c];
    // Reference point: the state before the next voxel to compute.
    uint32_t X = uint32_t(cs.x) + ox, Y = uint32_t(cs.y) + oy, Z = cs.z;
    int32_t rx = cs.pos[0], ry = cs.pos[1], rz = cs.pos[2];
    for (uint32_t i = cs.first, end = cs.first + cs.count; i < end;) {
      const uint32_t n = std::min(kBlock, end - i);
      const auto vX = hn::Set(d, int32_t(X)), vY = hn::Set(d, int32_t(Y));
      const auto vZ = hn::Set(d, int32_t(Z));
      const auto vrx = hn::Set(d, rx), vry = hn::Set(d, ry), vrz = hn::Set(d, rz);
      uint32_t j = 0;
      for (; j + N <= n; j += N) {
        const uint32_t k = i + j;
        const auto dx = hn::Sub(hn::PromoteTo(d, hn::LoadU(d16, vox.x.data() + k)), vrx);
        const auto dy = hn::Sub(hn::PromoteTo(d, hn::LoadU(d16, vox.y.data() + k)), vry);
        const auto dz = hn::Sub(hn::PromoteTo(d, hn::LoadU(d16, vox.z.data() + k)), vrz);
        const auto px = hn::Add(vX, hn::Add(hn::Add(hn::Mul(m0, dx), hn::Mul(m1, dy)), hn::Mul(m2, dz)));
        const auto py = hn::Add(vY, hn::Add(hn::Add(hn::Mul(m3, dx), hn::Mul(m4, dy)), hn::Mul(m5, dz)));
        const auto pz = hn::Add(
            vZ, hn::ShiftLeft<8>(hn::Add(hn::Add(hn::Mul(m6, dx), hn::Mul(m7, dy)), hn::Mul(m8, dz))));
        hn::Store(px, d, b.x + j);
        hn::Store(py, d, b.y + j);
        if (offsets) {
          const auto cx = hn::ShiftRight<8>(px), cy = hn::ShiftRight<8>(py);
          const auto in = hn::And(hn::Lt(hn::BitCast(du, cx), wlim), hn::Lt(hn::BitCast(du, cy), hlim));
          const auto off = hn::Add(hn::Mul(cy, vstride), cx);
          hn::Store(hn::IfThenElse(hn::RebindMask(d, in), off, none), d, b.off + j);
        }
        hn::Store(pz, d, reinterpret_cast<int32_t*>(b.z) + j);
        const auto nrm = hn::PromoteTo(d, hn::LoadU(du16, vox.normal.data() + k));
        const auto level = hn::And(hn::GatherOffset(d, level_row, nrm), low8);
        const auto col = hn::PromoteTo(d, hn::LoadU(du8, vox.colour.data() + k));
        const auto key = hn::Or(hn::ShiftLeft<8>(level), col);
        hn::Store(hn::And(hn::GatherOffset(d, colour_table, key), low8), d, b.index + j);
        if (rgb_table)
          hn::Store(hn::And(hn::GatherOffset(d, rgb_table, hn::Add(key, key)), low16), d, b.rgb + j);
      }
      for (; j < n; ++j) {  // the same sums for the last few voxels
        const uint32_t k = i + j;
        const uint32_t dx = uint32_t(vox.x[k] - rx), dy = uint32_t(vox.y[k] - ry),
                       dz = uint32_t(vox.z[k] - rz);
        b.x[j] = int32_t(X + mr[0] * dx + mr[1] * dy + mr[2] * dz);
        b.y[j] = int32_t(Y + mr[3] * dx + mr[4] * dy + mr[5] * dz);
        b.z[j] = Z + ((mr[6] * dx + mr[7] * dy + mr[8] * dz) << 8);
        const int32_t cx = b.x[j] >> 8, cy = b.y[j] >> 8;
        b.off[j] = unsigned(cx) < unsigned(p.width - 1) && unsigned(cy) < unsigned(p.height - 1)
                       ? cy * int32_t(p.ds) + cx
                       : -1;
        const unsigned key = unsigned(o.level_of_normal[vox.normal[k]]) * 256u + vox.colour[k];
        b.index[j] = o.colour_table[key];
        if (rgb_table) b.rgb[j] = o.rgb555_table[key];
      }
      for (j = 0; j < n; ++j) {  // stream order: ties keep the first voxel
        const uint16_t z = uint16_t(b.z[j] >> 16), rgb = rgb_table ? uint16_t(b.rgb[j]) : 0;
        const uint8_t ix = uint8_t(b.index[j]);
        const ptrdiff_t off = offsets ? b.off[j] : -1;
        if (off < 0) {
          p.plot<F>(b.x[j], b.y[j], z, ix, rgb);
        } else if constexpr (F == detail::Foot::small) {
          p.at(off, z, ix, rgb);
        } else {
          p.at(off, z, ix, rgb);  // the 2×2 block's pixels in row order
          p.at(off + 1, z, ix, rgb);
          p.at(off + p.ds, z, ix, rgb);
          p.at(off + p.ds + 1, z, ix, rgb);
        }
      }
      X = uint32_t(b.x[n - 1]);
      Y = uint32_t(b.y[n - 1]);
      Z = b.z[n - 1];
      rx = vox.x[i + n - 1];
      ry = vox.y[i + n - 1];
      rz = vox.z[i + n - 1];
      i += n;
    }
  }
}

void SplatViewSimd(const PreparedView& view, const SplatTarget& target, ClipCounts& counts) {
  detail::Plotter p(target);
  Block block;
  for (const PreparedObject& o : view.objects) {
    counts.voxels += detail::voxels_of(view, o);
    switch (detail::foot_of(view, o)) {
      case detail::Foot::small: DrawObject<detail::Foot::small>(view, o, p, block); break;
      case detail::Foot::block: DrawObject<detail::Foot::block>(view, o, p, block); break;
      case detail::Foot::cover:
        p.cover_hx = detail::cover_half_fixed(o.cover_half_x);
        p.cover_hy = detail::cover_half_fixed(o.cover_half_y);
        DrawObject<detail::Foot::cover>(view, o, p, block);
        break;
    }
  }
  counts.clipped += p.clipped;
}

}  // namespace HWY_NAMESPACE
}  // namespace cvrsplat::render
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cvrsplat::render {
HWY_EXPORT(SplatViewSimd);

void splat_view_simd(const PreparedView& view, const SplatTarget& target, ClipCounts& counts) {
  HWY_DYNAMIC_DISPATCH(SplatViewSimd)(view, target, counts);
}
}  // namespace cvrsplat::render
#endif
