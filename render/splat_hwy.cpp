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
//
// Footprints inside the canvas take the run path (DrawRuns): at small zooms
// a voxel is a fraction of a pixel, so several voxels in a row land on the
// same pixel. Under the strict depth test (engine-render §2) a sequence of
// plots of one pixel leaves the same result as one plot of its first voxel
// of minimum depth, and plots of different pixels commute. So each vector
// reduces its runs of equal pixel offset to that voxel (a segmented
// "first minimum" scan over key = depth·kBlock + voxel), and only the run
// winners are depth-tested, in stream order; colours are looked up only for
// pixels that are written. A 2×2 block with the same top-left pixel covers
// the same four pixels with the same depth, so the same reduction holds.
// For 1×1 footprints on AVX-512 with conflict detection the reduction
// joins every lane of a pixel, adjacent or not (ConflictWinners): footprints
// of different pixels do not overlap, so plots commute within a vector.
// 2×2 blocks of neighbouring pixels overlap, so there only adjacent lanes
// join: a later tie moved ahead of a plot in between would win wrongly.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/splat_hwy.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "render/splat.h"
#include "render/detail/splat_plot.h"

HWY_BEFORE_NAMESPACE();
namespace cvrsplat::render {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Voxels computed before they are plotted. A run winner's key is
// depth << kVoxelBits | its voxel's index in the block. 1024 rather than
// 256: fewer switches between the vector part and the winner plots (issue
// 18 item 5, bench/NOTES.md: 4–14 % on the real files measured; 64 was
// 15–35 % slower, 2048 and 4096 no faster than 1024). Under 32768, as the
// 16-bit position differences of WalkVectors need.
constexpr int kVoxelBits = 10;
constexpr uint32_t kBlock = 1u << kVoxelBits;

using Tail = int16_t[3][64];  // the last voxels of a LOD, padded for whole-vector loads

struct Block {
  alignas(64) int32_t x[kBlock];
  alignas(64) int32_t y[kBlock];
  alignas(64) uint32_t z[kBlock];  // full 16.16 accumulator
  alignas(64) int32_t index[kBlock];
  alignas(64) int32_t rgb[kBlock];
  alignas(64) int32_t off[kBlock];  // pixel offset when the footprint is inside, else −1
  // Run winners of the current block, in stream order (DrawRuns), with room
  // for one whole vector stored past the last one.
  alignas(64) int32_t win_off[kBlock + 64];
  alignas(64) uint32_t win_key[kBlock + 64];  // depth << kVoxelBits | voxel index in the block
  Tail tail;
};

#if HWY_TARGET > HWY_AVX3
// Lane indices of the set bits of an 8-bit mask, in order (the rest 0).
// Highway 1.0.3's Compress for 256-bit and narrower vectors copies its own
// 1 KiB table onto the stack on every call, which cost more than the scan.
struct CompressTable {
  alignas(32) int32_t lanes[256][8];
  CompressTable() {
    for (int m = 0; m < 256; ++m) {
      int n = 0;
      for (int l = 0; l < 8; ++l) lanes[m][l] = 0;
      for (int l = 0; l < 8; ++l)
        if (m & (1 << l)) lanes[m][n++] = l;
    }
  }
};
#endif

// The lanes of A and of B where M is set, moved to the front in order.
template <class D, class V, class M>
HWY_INLINE void CompressBoth(D d, M m, V& a, V& b) {
#if HWY_TARGET <= HWY_AVX3
  (void)d;
  a = hn::Compress(a, m);
  b = hn::Compress(b, m);
#else
  static const CompressTable table;
  static_assert(HWY_MAX_BYTES / 4 <= 8, "the table holds 8 lanes");
  uint8_t bits[8] = {};
  hn::StoreMaskBits(d, m, bits);
  const auto pick = hn::SetTableIndices(d, table.lanes[bits[0]]);
  a = hn::TableLookupLanes(a, pick);
  b = hn::TableLookupLanes(b, pick);
#endif
}

// Plotting through precomputed offsets is possible for this target.
inline bool offsets_usable(const detail::Plotter& p) {
  return p.shared_offsets() && int64_t(p.ds) * (p.height + 1) < int64_t(INT32_MAX);
}

// Plots the block's run winners in order; the colour is looked up only for
// a pixel that is written (a 2×2 block needs it for any of its four).
// A vector of winners first gathers the depths they would replace: a winner
// not nearer than those can never be written (depths only decrease), so
// only the others are plotted, in order, each tested again against the
// depth as it is then (an earlier winner may have written the same pixel).
// Most winners fail (they are behind the surface already drawn), so this
// replaces a mispredicted branch per winner with one gather per vector.
template <detail::Foot F>
void PlotWinners(const PreparedObject& o, const core::Voxels& vox, uint32_t base,
                 const detail::Plotter& p, const Block& b, size_t count) {
  const auto colour_key = [&](uint32_t key) {
    const uint32_t k = base + (key & (kBlock - 1));
    return unsigned(o.level_of_normal[vox.normal[k]]) * 256u + vox.colour[k];
  };
  const auto plot = [&](size_t w) {
    const ptrdiff_t off = b.win_off[w];
    const uint32_t key = b.win_key[w];
    const uint16_t z = uint16_t(key >> kVoxelBits);
    if constexpr (F == detail::Foot::small) {
      uint16_t& dst = p.depth[off];
      if (z >= dst) return;
      dst = z;
      const unsigned ck = colour_key(key);
      p.index[off] = o.colour_table[ck];
      if (p.rgb555) p.rgb555[off] = o.rgb555_table[ck];
    } else {
      if (z >= p.depth[off] && z >= p.depth[off + 1] && z >= p.depth[off + p.ds] &&
          z >= p.depth[off + p.ds + 1])
        return;
      const unsigned ck = colour_key(key);
      const uint8_t ix = o.colour_table[ck];
      const uint16_t rgb = o.rgb555_table ? o.rgb555_table[ck] : uint16_t(0);
      p.at(off, z, ix, rgb);  // row order, as the reference
      p.at(off + 1, z, ix, rgb);
      p.at(off + p.ds, z, ix, rgb);
      p.at(off + p.ds + 1, z, ix, rgb);
    }
  };
  size_t w = 0;
#if HWY_TARGET != HWY_SCALAR
  const hn::ScalableTag<int32_t> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const size_t N = hn::Lanes(d);
  // Two adjacent 16-bit depths per 32-bit gather (byte offset 2·off); the
  // winners' footprints are inside the canvas, so off + 1 (and, for 2×2,
  // off + ds + 1) is too.
  const int32_t* depth_pairs = reinterpret_cast<const int32_t*>(p.depth);
  const auto low16 = hn::Set(du, 0xFFFFu);
  const auto row = hn::Set(d, int32_t(2 * p.ds));
  for (; w + N <= count; w += N) {
    const auto z = hn::ShiftRight<kVoxelBits>(hn::LoadU(du, b.win_key + w));
    const auto at = hn::ShiftLeft<1>(hn::LoadU(d, b.win_off + w));
    const auto top = hn::BitCast(du, hn::GatherOffset(d, depth_pairs, at));
    auto nearer = hn::Lt(z, hn::And(top, low16));
    if constexpr (F != detail::Foot::small) {
      const auto bottom = hn::BitCast(du, hn::GatherOffset(d, depth_pairs, hn::Add(at, row)));
      nearer = hn::Or(hn::Or(nearer, hn::Lt(z, hn::ShiftRight<16>(top))),
                      hn::Or(hn::Lt(z, hn::And(bottom, low16)), hn::Lt(z, hn::ShiftRight<16>(bottom))));
    }
    uint8_t bytes[8] = {};
    hn::StoreMaskBits(du, nearer, bytes);
    uint64_t bits;
    std::memcpy(&bits, bytes, 8);
    for (; bits; bits &= bits - 1) plot(w + size_t(__builtin_ctzll(bits)));
  }
#endif
  for (; w < count; ++w) plot(w);
}

// Calls VEC(k, j, n, active, px, py, pz) for every vector of voxels of the
// object's drawn chains in stream order (k the first voxel's index, j its
// index in the block of n, px/py/pz its 24.8 positions and 16.16 depth
// accumulators; lanes past the block are inactive), then BLOCK_END(i, n) after
// the vectors of each block starting at voxel i. Positions come from the
// block's reference voxel by 16-bit wrapping differences, exact for any walk
// of fewer than 32768 steps (engine-details §2: steps are sums of Mr).
template <class D, class VecFn, class EndFn>
HWY_INLINE void WalkVectors(D d, const PreparedView& v, const PreparedObject& o, Tail& tail,
                            VecFn&& vec, EndFn&& block_end) {
  const hn::Rebind<int16_t, D> d16;
  const size_t N = hn::Lanes(d);
  const core::Voxels& vox = o.lod->voxels;
  const size_t nvox = vox.size();
  const uint32_t* mr = reinterpret_cast<const uint32_t*>(o.mr);
  const auto m0 = hn::Set(d, o.mr[0]), m1 = hn::Set(d, o.mr[1]), m2 = hn::Set(d, o.mr[2]);
  const auto m3 = hn::Set(d, o.mr[3]), m4 = hn::Set(d, o.mr[4]), m5 = hn::Set(d, o.mr[5]);
  const auto m6 = hn::Set(d, o.mr[6]), m7 = hn::Set(d, o.mr[7]), m8 = hn::Set(d, o.mr[8]);
  // When every |Mr| entry is below 2^15 (a voxel step under 128 px, i.e.
  // every real view) a row of Mr·Δv is two 16-bit pair products (vpmaddwd):
  // the pair sums are exact in int32, so the wrapped totals equal the
  // reference's 32-bit products. Otherwise three 32-bit multiplies.
  using V = hn::Vec<D>;
#if HWY_TARGET != HWY_SCALAR  // one lane has no 16-bit pairs
  const hn::Repartition<int16_t, D> dw;
  bool pairs = true;
  for (int e = 0; e < 9; ++e) pairs &= o.mr[e] >= -32767 && o.mr[e] <= 32767;
  const auto pair = [&](int a, int b) {
    return hn::BitCast(dw, hn::Set(d, int32_t((uint32_t(o.mr[a]) & 0xFFFFu) | (uint32_t(b < 0 ? 0 : o.mr[b]) << 16))));
  };
  const auto p01 = pair(0, 1), p2 = pair(2, -1), p34 = pair(3, 4), p5 = pair(5, -1);
  const auto p67 = pair(6, 7), p8 = pair(8, -1);
  const auto dot = [&](auto xy, auto zs, auto mxy, auto mz, V acc) {
    V odd = hn::Zero(d);
    acc = hn::ReorderWidenMulAccumulate(d, xy, mxy, acc, odd);
    acc = hn::ReorderWidenMulAccumulate(d, zs, mz, acc, odd);
    return hn::RearrangeToOddPlusEven(acc, odd);
  };
#endif
  const uint32_t ox = uint32_t(v.origin_x) * 256u, oy = uint32_t(v.origin_y) * 256u;
  for (uint32_t c = 0; c < o.chain_count; ++c) {
    const ChainStart& cs = v.chains[o.first_chain + c];
    uint32_t X = uint32_t(cs.x) + ox, Y = uint32_t(cs.y) + oy, Z = cs.z;
    int16_t rx = cs.pos[0], ry = cs.pos[1], rz = cs.pos[2];
    for (uint32_t i = cs.first, end = cs.first + cs.count; i < end;) {
      const uint32_t n = std::min(kBlock, end - i);
      const auto vX = hn::Set(d, int32_t(X)), vY = hn::Set(d, int32_t(Y)), vZ = hn::Set(d, int32_t(Z));
      const auto vrx = hn::Set(d16, rx), vry = hn::Set(d16, ry), vrz = hn::Set(d16, rz);
      for (uint32_t j = 0; j < n; j += uint32_t(N)) {
        const uint32_t k = i + j;
        const int16_t *sx = vox.x.data() + k, *sy = vox.y.data() + k, *sz = vox.z.data() + k;
        if (k + N > nvox) {  // a vector past the LOD's end reads a padded copy
          for (size_t l = 0; l < N; ++l) {
            tail[0][l] = k + l < nvox ? sx[l] : 0;
            tail[1][l] = k + l < nvox ? sy[l] : 0;
            tail[2][l] = k + l < nvox ? sz[l] : 0;
          }
          sx = tail[0], sy = tail[1], sz = tail[2];
        }
        const auto dx = hn::PromoteTo(d, hn::Sub(hn::LoadU(d16, sx), vrx));
        const auto dy = hn::PromoteTo(d, hn::Sub(hn::LoadU(d16, sy), vry));
        const auto dz = hn::PromoteTo(d, hn::Sub(hn::LoadU(d16, sz), vrz));
        V px, py, pz;
#if HWY_TARGET != HWY_SCALAR
        if (pairs) {
          // (dx, dy) and (dz, sign) as 16-bit pairs against (m0, m1), (m2, 0).
          const auto xy = hn::OddEven(hn::BitCast(dw, hn::ShiftLeft<16>(dy)), hn::BitCast(dw, dx));
          const auto zs = hn::BitCast(dw, dz);
          px = dot(xy, zs, p01, p2, vX);
          py = dot(xy, zs, p34, p5, vY);
          pz = hn::Add(vZ, hn::ShiftLeft<8>(dot(xy, zs, p67, p8, hn::Zero(d))));
        } else
#endif
        {
          px = hn::Add(vX, hn::Add(hn::Add(hn::Mul(m0, dx), hn::Mul(m1, dy)), hn::Mul(m2, dz)));
          py = hn::Add(vY, hn::Add(hn::Add(hn::Mul(m3, dx), hn::Mul(m4, dy)), hn::Mul(m5, dz)));
          pz = hn::Add(vZ, hn::ShiftLeft<8>(hn::Add(hn::Add(hn::Mul(m6, dx), hn::Mul(m7, dy)), hn::Mul(m8, dz))));
        }
        vec(k, j, n, hn::FirstN(d, n - j), px, py, pz);
      }
      block_end(i, n);
      const uint32_t last = i + n - 1;  // the reference for the next block
      const uint32_t dx = uint32_t(int32_t(int16_t(vox.x[last] - rx)));
      const uint32_t dy = uint32_t(int32_t(int16_t(vox.y[last] - ry)));
      const uint32_t dz = uint32_t(int32_t(int16_t(vox.z[last] - rz)));
      X += mr[0] * dx + mr[1] * dy + mr[2] * dz;
      Y += mr[3] * dx + mr[4] * dy + mr[5] * dz;
      Z += (mr[6] * dx + mr[7] * dy + mr[8] * dz) << 8;
      rx = vox.x[last], ry = vox.y[last], rz = vox.z[last];
      i += n;
    }
  }
}

// Re-evaluated on every pass of foreach_target.
#undef CVRSPLAT_SPLAT_CONFLICT
// GCC only: clang 14 does not give a function the target of a `#pragma clang attribute push`
// nested inside foreach_target's own, so ConflictWinners would be compiled without AVX-512CD
// (an error). Clang builds (the fuzzers) take the adjacent-run scan: the same bytes.
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3 && !defined(CVRSPLAT_NO_CONFLICT) && !HWY_COMPILER_CLANG
#define CVRSPLAT_SPLAT_CONFLICT 1
// Highway 1.0.3's AVX3 target does not enable AVX-512CD; DrawRuns is
// compiled with it and takes the conflict path only when the CPU has it.
HWY_PUSH_ATTRIBUTES(HWY_TARGET_STR ",avx512cd")
inline bool has_conflict_detection() {
  static const bool yes = __builtin_cpu_supports("avx512cd");
  return yes;
}

// 1×1 footprints only: the winner of each pixel within one vector of 16
// plots is its smallest key (depth·kBlock + voxel), whichever lanes hit it,
// adjacent or not: plots of different pixels commute and the key orders
// equal depths by stream order (issue 18, "compositing is order-free").
// vpconflictd links every lane to the nearest earlier lane of the same
// offset; 4 steps of pointer jumping carry the minimum of each group of up
// to 16 lanes to its last lane. The last lanes are the first of their
// groups in reversed lane order (a second vpconflictd), which is cheaper
// than OR-ing the 16 conflict masks together. OFF must be ≥ 0 exactly in
// the lanes inside the canvas. Returns OFF and KEY in reversed lane order
// and the mask of the winners among them, which hit distinct pixels.
HWY_INLINE __mmask16 ConflictWinners(__m512i& off, __m512i& key) {
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i earlier = _mm512_conflict_epi32(off);
  const __mmask16 linked = _mm512_test_epi32_mask(earlier, earlier);
  // The nearest earlier lane of the group (31 − lzcnt), or the lane itself.
  __m512i link = _mm512_mask_sub_epi32(lane, linked, _mm512_set1_epi32(31), _mm512_lzcnt_epi32(earlier));
  for (int step = 0; step < 4; ++step) {  // lane i: min over 2^(step+1) members
    key = _mm512_min_epu32(key, _mm512_permutexvar_epi32(link, key));
    if (step < 3) link = _mm512_permutexvar_epi32(link, link);
  }
  const __m512i reversed = _mm512_setr_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  off = _mm512_permutexvar_epi32(reversed, off);
  key = _mm512_permutexvar_epi32(reversed, key);
  const __m512i later = _mm512_conflict_epi32(off);
  return _mm512_mask_testn_epi32_mask(_mm512_cmpge_epi32_mask(off, _mm512_setzero_si512()), later, later);
}
#endif

// The run path for 1×1 and 2×2 footprints (see the top of the file); needs
// offsets_usable.
template <detail::Foot F>
void DrawRuns(const PreparedView& v, const PreparedObject& o, detail::Plotter& p, Block& b) {
  const hn::ScalableTag<int32_t> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const size_t N = hn::Lanes(d);
  const core::Voxels& vox = o.lod->voxels;
  const auto wlim = hn::Set(du, uint32_t(p.width - 1)), hlim = hn::Set(du, uint32_t(p.height - 1));
  const auto vstride = hn::Set(d, int32_t(p.ds));
  const auto lane = hn::Iota(d, 0);
  // Lanes off the canvas (or past the block) get distinct negative offsets,
  // so that they form no group (ConflictWinners) or run.
  const auto none = hn::Sub(hn::Set(d, -1), lane);
  // Lane permutations: the lane s further on (the last lane past the end,
  // which is a later voxel too) for the scan, and the previous lane.
  alignas(64) int32_t idx[64];
  const auto table = [&](int s) {
    for (size_t l = 0; l < N; ++l) idx[l] = int32_t(std::clamp<ptrdiff_t>(ptrdiff_t(l) + s, 0, ptrdiff_t(N) - 1));
    return hn::SetTableIndices(d, idx);
  };
  const auto next1 = table(1), next2 = table(2), next4 = table(4), next8 = table(8), prev = table(-1);
  const auto first_lane = hn::FirstN(d, 1);
  const auto last_lane = hn::Eq(lane, hn::Set(d, int32_t(N) - 1));
  // Segmented suffix minimum within runs of adjacent lanes (joining equal
  // offsets that are not adjacent could pick a later tie ahead of an
  // earlier one). END is all ones once lanes i..i+s reach the run's end;
  // then the unsigned minimum with it keeps the key.
  const auto scan = [&](auto& key, auto& end, const auto& next) {
    const auto later = hn::Or(hn::TableLookupLanes(key, next), end);
    key = hn::BitCast(d, hn::Min(hn::BitCast(du, key), hn::BitCast(du, later)));
    end = hn::Or(end, hn::TableLookupLanes(end, next));
  };

  size_t winners = 0;
#ifdef CVRSPLAT_SPLAT_CONFLICT
  const bool conflict = has_conflict_detection();
#endif
  const auto vec = [&](uint32_t k, uint32_t j, uint32_t n, auto active, auto px, auto py, auto pz) {
    const auto cx = hn::ShiftRight<8>(px), cy = hn::ShiftRight<8>(py);
    const auto in = hn::And(active, hn::RebindMask(d, hn::And(hn::Lt(hn::BitCast(du, cx), wlim),
                                                              hn::Lt(hn::BitCast(du, cy), hlim))));
    const auto out = hn::AndNot(in, active);
    if constexpr (F == detail::Foot::block) {
      if (!hn::AllFalse(d, out)) {
        // An edge footprint moves inward (splat_plot.h): plot this vector
        // voxel by voxel, after the winners before it.
        PlotWinners<F>(o, vox, k - j, p, b, winners);
        winners = 0;
        hn::Store(px, d, b.x);
        hn::Store(py, d, b.y);
        hn::Store(pz, d, reinterpret_cast<int32_t*>(b.z));
        for (size_t l = 0; l < N && j + l < n; ++l) {
          const uint32_t kk = k + uint32_t(l);
          const unsigned ck = unsigned(o.level_of_normal[vox.normal[kk]]) * 256u + vox.colour[kk];
          p.plot<F>(b.x[l], b.y[l], uint16_t(b.z[l] >> 16), o.colour_table[ck],
                    o.rgb555_table ? o.rgb555_table[ck] : uint16_t(0));
        }
        return;
      }
    } else {
      p.clipped += hn::CountTrue(d, out);
    }
    const auto off = hn::IfThenElse(in, hn::Add(hn::Mul(cy, vstride), cx), none);
    auto key = hn::Or(hn::BitCast(d, hn::ShiftLeft<kVoxelBits>(hn::ShiftRight<16>(hn::BitCast(du, pz)))),
                      hn::Add(lane, hn::Set(d, int32_t(j))));
    auto won = off;
    decltype(hn::FirstN(d, 0)) start;
#ifdef CVRSPLAT_SPLAT_CONFLICT
    if (F == detail::Foot::small && conflict) {
      start.raw = ConflictWinners(won.raw, key.raw);
    } else
#endif
    {
      auto end = hn::VecFromMask(d, hn::Or(last_lane, hn::Ne(hn::TableLookupLanes(off, next1), off)));
      if (N > 1) scan(key, end, next1);
      if (N > 2) scan(key, end, next2);
      if (N > 4) scan(key, end, next4);
      if (N > 8) scan(key, end, next8);
      for (size_t s = 16; s < N; s *= 2) scan(key, end, table(int(s)));
      start = hn::And(in, hn::Or(first_lane, hn::Ne(hn::TableLookupLanes(off, prev), off)));
    }
    CompressBoth(d, start, won, key);
    hn::StoreU(won, d, b.win_off + winners);
    hn::StoreU(hn::BitCast(du, key), du, b.win_key + winners);
    winners += hn::CountTrue(d, start);
  };
  const auto block_end = [&](uint32_t i, uint32_t) {
    PlotWinners<F>(o, vox, i, p, b, winners);
    winners = 0;
  };
  WalkVectors(d, v, o, b.tail, vec, block_end);
}
#ifdef CVRSPLAT_SPLAT_CONFLICT
HWY_POP_ATTRIBUTES
#endif

PositionBounds ObjectBoundsSimd(const PreparedView& v, const PreparedObject& o) {
  const hn::ScalableTag<int32_t> d;
  const auto high = hn::Set(d, INT32_MAX), low = hn::Set(d, INT32_MIN);
  auto x0 = high, y0 = high, x1 = low, y1 = low;
  alignas(64) Tail tail;
  const auto vec = [&](uint32_t, uint32_t, uint32_t, auto active, auto px, auto py, auto) {
    x0 = hn::Min(x0, hn::IfThenElse(active, px, high));
    y0 = hn::Min(y0, hn::IfThenElse(active, py, high));
    x1 = hn::Max(x1, hn::IfThenElse(active, px, low));
    y1 = hn::Max(y1, hn::IfThenElse(active, py, low));
  };
  WalkVectors(d, v, o, tail, vec, [](uint32_t, uint32_t) {});
  PositionBounds r;
  r.voxels = detail::voxels_of(v, o);
  r.x0 = hn::GetLane(hn::MinOfLanes(d, x0));
  r.y0 = hn::GetLane(hn::MinOfLanes(d, y0));
  r.x1 = hn::GetLane(hn::MaxOfLanes(d, x1));
  r.y1 = hn::GetLane(hn::MaxOfLanes(d, y1));
  return r;
}

template <detail::Foot F>
void DrawObject(const PreparedView& v, const PreparedObject& o, detail::Plotter& p, Block& b) {
  const hn::ScalableTag<int32_t> d;
  const hn::Rebind<uint16_t, decltype(d)> du16;
  const hn::Rebind<uint8_t, decltype(d)> du8;
  const size_t N = hn::Lanes(d);
  const core::Voxels& vox = o.lod->voxels;
  const int32_t* level_row = reinterpret_cast<const int32_t*>(o.level_of_normal);
  const int32_t* colour_table = reinterpret_cast<const int32_t*>(o.colour_table);
  const int32_t* rgb_table = reinterpret_cast<const int32_t*>(o.rgb555_table);
  const auto low8 = hn::Set(d, 0xFF), low16 = hn::Set(d, 0xFFFF);
  // Footprints wholly inside the canvas (the same test for 1×1 and 2×2,
  // splat_plot.h) are plotted through a precomputed offset; the rest, and
  // every cover splat, through the full plot with the edge rule.
  const bool offsets = F != detail::Foot::cover && offsets_usable(p);
  const hn::RebindToUnsigned<decltype(d)> du;
  const auto wlim = hn::Set(du, uint32_t(p.width - 1)), hlim = hn::Set(du, uint32_t(p.height - 1));
  const auto vstride = hn::Set(d, int32_t(p.ds)), none = hn::Set(d, -1);

  const auto vec = [&](uint32_t k, uint32_t j, uint32_t n, auto, auto px, auto py, auto pz) {
    hn::Store(px, d, b.x + j);
    hn::Store(py, d, b.y + j);
    hn::Store(pz, d, reinterpret_cast<int32_t*>(b.z) + j);
    if (offsets) {
      const auto cx = hn::ShiftRight<8>(px), cy = hn::ShiftRight<8>(py);
      const auto in = hn::And(hn::Lt(hn::BitCast(du, cx), wlim), hn::Lt(hn::BitCast(du, cy), hlim));
      const auto off = hn::Add(hn::Mul(cy, vstride), cx);
      hn::Store(hn::IfThenElse(hn::RebindMask(d, in), off, none), d, b.off + j);
    }
    if (j + N <= n) {
      const auto nrm = hn::PromoteTo(d, hn::LoadU(du16, vox.normal.data() + k));
      const auto level = hn::And(hn::GatherOffset(d, level_row, nrm), low8);
      const auto col = hn::PromoteTo(d, hn::LoadU(du8, vox.colour.data() + k));
      const auto key = hn::Or(hn::ShiftLeft<8>(level), col);
      hn::Store(hn::And(hn::GatherOffset(d, colour_table, key), low8), d, b.index + j);
      if (rgb_table)
        hn::Store(hn::And(hn::GatherOffset(d, rgb_table, hn::Add(key, key)), low16), d, b.rgb + j);
      return;
    }
    for (uint32_t l = j; l < n; ++l) {  // a block's last voxels: no loads past them
      const uint32_t kk = k + (l - j);
      const unsigned key = unsigned(o.level_of_normal[vox.normal[kk]]) * 256u + vox.colour[kk];
      b.index[l] = o.colour_table[key];
      if (rgb_table) b.rgb[l] = o.rgb555_table[key];
    }
  };
  const auto block_end = [&](uint32_t, uint32_t n) {
    for (uint32_t j = 0; j < n; ++j) {  // stream order: ties keep the first voxel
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
  };
  WalkVectors(d, v, o, b.tail, vec, block_end);
}

template <detail::Foot F>
void DrawFootprint(const PreparedView& v, const PreparedObject& o, detail::Plotter& p, Block& b) {
  if (offsets_usable(p))
    DrawRuns<F>(v, o, p, b);
  else
    DrawObject<F>(v, o, p, b);
}

void SplatViewSimd(const PreparedView& view, const SplatTarget& target, ClipCounts& counts) {
  detail::Plotter p(target);
  Block block;
  for (const PreparedObject& o : view.objects) {
    counts.voxels += detail::voxels_of(view, o);
    switch (detail::foot_of(view, o)) {
      case detail::Foot::small: DrawFootprint<detail::Foot::small>(view, o, p, block); break;
      case detail::Foot::block: DrawFootprint<detail::Foot::block>(view, o, p, block); break;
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
HWY_EXPORT(ObjectBoundsSimd);

PositionBounds object_bounds_simd(const PreparedView& view, const PreparedObject& object) {
  return HWY_DYNAMIC_DISPATCH(ObjectBoundsSimd)(view, object);
}

void splat_view_simd(const PreparedView& view, const SplatTarget& target, ClipCounts& counts) {
  HWY_DYNAMIC_DISPATCH(SplatViewSimd)(view, target, counts);
}
}  // namespace cvrsplat::render
#endif
