// The Highway walk kernel, bit-identical to walk_run_scalar (cvr-format §2).
//
// A vector of N entries is decoded at once: the 3-byte entries are gathered
// into 32-bit lanes with two lane permutes, a blend and a masked shift, each
// direction code becomes a packed step Δx + Δy·2^10 + Δz·2^20 (a table
// lookup), and an inclusive prefix sum over the lanes (log₂N permute + add
// steps) gives every voxel's offset from the previous vector's last voxel.
// The packed sum is exact: N ≤ 16 steps move each field by at most ±16, so
// with a bias of 512 per field no field carries into the next. The running
// position is kept as three broadcast vectors, so the only loop-carried
// chain is one add and one permute per coordinate. The vector holding a
// code ≥ 26 (the STOP at a chain's end, or an invalid code) or the last
// entries is stored under a mask up to where the contract says to stop;
// entries too near the end of the readable bytes for a vector load are left
// to the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/walk_hwy.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

#include "core/model.h"
#include "core/walk.h"

HWY_BEFORE_NAMESPACE();
namespace cvrsplat::core {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

constexpr int32_t kFieldBias = 512;  // per 10-bit field of the packed step sum
constexpr int32_t kPackedBias = kFieldBias + (kFieldBias << 10) + (kFieldBias << 20);
constexpr size_t kMaxLanes = 16;     // 32-bit lanes of the widest target (AVX-512)
constexpr size_t kTableSize = 32;    // direction codes 0..31 (26..31 never reach the lookup)

// Packed step of each direction code (§2: dd = d + (d ≥ 13), Δ = base-3 digits of dd − 1).
struct StepTable {
  alignas(64) int32_t step[kTableSize] = {};
  StepTable() {
    const auto& s = direction_steps();
    for (int d = 0; d < 26; ++d) step[d] = s[d].dx + (s[d].dy << 10) + (s[d].dz << 20);
  }
};

// GCC rematerialises broadcast constants inside the loop (a move and a
// broadcast on the shuffle port each time) rather than keep them in the 32
// vector registers; an empty asm that "changes" the value keeps it in one.
template <class V>
HWY_INLINE V Pinned(V v) {
#if HWY_ARCH_X86 && HWY_TARGET != HWY_EMU128 && HWY_TARGET != HWY_SCALAR
  asm("" : "+v"(v.raw));
#endif
  return v;
}

size_t WalkRunSimd(const uint8_t* src, size_t count, size_t readable, WalkPos& pos,
                   const WalkOut& out) {
#if HWY_TARGET == HWY_SCALAR
  return walk_run_scalar(src, count, readable, pos, out);  // one lane: nothing to gain
#else
  const hn::ScalableTag<int32_t> di;
  const hn::RebindToUnsigned<decltype(di)> du;
  const hn::Repartition<uint8_t, decltype(du)> dbytes;
  const hn::Rebind<int16_t, decltype(di)> di16;
  const hn::Rebind<uint16_t, decltype(di)> du16;
  const hn::Rebind<uint8_t, decltype(di)> du8;
  const size_t N = hn::Lanes(di);
  // Lane i's entry starts at byte 3i = 4k + s. For s = 0, 1 all three bytes
  // lie in word k of the vector loaded at src; for s = 2, 3 in word k of the
  // vector loaded at src + 2. So one permute of each, a blend and a shift
  // by 8 bits for odd s gather every entry into the low 24 bits of a lane.
  if (N != hn::MaxLanes(di) || N < 4 || N > kMaxLanes) return walk_run_scalar(src, count, readable, pos, out);
  alignas(64) int32_t word[kMaxLanes], upper[kMaxLanes], odd[kMaxLanes];
  for (size_t i = 0; i < N; ++i) {
    word[i] = int32_t(3 * i / 4);
    upper[i] = (3 * i % 4) >= 2 ? -1 : 0;
    odd[i] = (3 * i % 2) ? -1 : 0;
  }
  const auto idx_word = hn::SetTableIndices(du, word);
  const auto from_upper = hn::RebindMask(du, hn::MaskFromVec(hn::Load(di, upper)));
  const auto shift_odd = hn::RebindMask(du, hn::MaskFromVec(hn::Load(di, odd)));

  // Step tables of N codes each; ceil(26 / N) of them.
  using V = hn::Vec<decltype(di)>;
  using M = hn::Mask<decltype(di)>;
  static const StepTable table;
  constexpr size_t kTables = (26 + hn::MaxLanes(di) - 1) / hn::MaxLanes(di);
  V step_table[kTables];
  V table_start[kTables];  // code t·N − 1: codes above it come from table t or later
  for (size_t t = 0; t < kTables; ++t) {
    step_table[t] = Pinned(hn::Load(di, table.step + t * N));
    table_start[t] = Pinned(hn::Set(di, int32_t(t * N) - 1));
  }
  const auto code_mask = Pinned(hn::Set(di, int32_t(N - 1)));

  // Prefix-sum permutes: lane i takes lane i − k (k = 1, 2, 4, ...), the
  // first k lanes take 0. MaxLanes is a constant, so the scan unrolls.
  constexpr size_t kMaxSteps = hwy::CeilLog2(hn::MaxLanes(di));
  alignas(64) int32_t lanes[kMaxLanes];
  V back[kMaxSteps > 0 ? kMaxSteps : 1];
  M tail[kMaxSteps > 0 ? kMaxSteps : 1];  // lanes k.. that add
  for (size_t s = 0; s < kMaxSteps; ++s) {
    const size_t k = size_t(1) << s;
    for (size_t i = 0; i < N; ++i) lanes[i] = int32_t(i >= k ? i - k : 0);
    back[s] = hn::Load(di, lanes);
    tail[s] = hn::Not(hn::FirstN(di, k));
  }
  // The normal (§3.1) is b0 & 7 : b1, i.e. bytes 1, 0 of each lane, masked.
  alignas(16) static constexpr uint8_t kNormalBytes[16] = {1, 0, 0x80, 0x80, 5, 4, 0x80, 0x80,
                                                           9, 8, 0x80, 0x80, 13, 12, 0x80, 0x80};
  const auto normal_bytes = hn::LoadDup128(dbytes, kNormalBytes);
  for (size_t i = 0; i < N; ++i) lanes[i] = int32_t(N - 1);
  const auto idx_last = hn::SetTableIndices(di, lanes);

  auto bx = hn::Set(di, pos[0] - kFieldBias);
  auto by = hn::Set(di, pos[1] - kFieldBias);
  auto bz = hn::Set(di, pos[2] - kFieldBias);
  const auto field = Pinned(hn::Set(di, 1023));
  const auto bias = Pinned(hn::Set(di, kPackedBias));
  const auto unbias = Pinned(hn::Set(di, kFieldBias));
  const auto stop = Pinned(hn::Set(di, int32_t(kDirStop) - 1));
  const auto code_bits = Pinned(hn::Set(di, 31));
  const auto normal_bits = Pinned(hn::Set(di, 0x7FF));
  // Local copies: the stores below could otherwise alias `out`'s members.
  int16_t* const ox = out.x;
  int16_t* const oy = out.y;
  int16_t* const oz = out.z;
  uint16_t* const on = out.normal;
  uint8_t* const oc = out.colour;
  uint8_t* const od = out.dir;

  // The entries of one vector from entry i: lanes of the step codes d and
  // of x, y, z, normal and colour, positions relative to bx, by, bz. Reads
  // 4N + 2 bytes from entry i.
  struct Lanes {
    V d, x, y, z, normal, colour;
  };
  const auto decode = [&](size_t i) HWY_ATTR {
    Lanes l;
    const auto at0 = hn::TableLookupLanes(hn::BitCast(du, hn::LoadU(dbytes, src + 3 * i)), idx_word);
    const auto at2 = hn::TableLookupLanes(hn::BitCast(du, hn::LoadU(dbytes, src + 3 * i + 2)), idx_word);
    const auto entry = hn::IfThenElse(from_upper, at2, at0);
    // b0 | b1 << 8 | b2 << 16 | junk << 24
    const auto e = hn::BitCast(di, hn::IfThenElse(shift_odd, hn::ShiftRight<8>(entry), entry));
    l.d = hn::And(hn::ShiftRight<3>(e), code_bits);
    const auto code = hn::IndicesFromVec(di, hn::And(l.d, code_mask));
    auto sum = hn::TableLookupLanes(step_table[0], code);
    for (size_t t = 1; t < kTables; ++t) {
      const auto from_t = hn::TableLookupLanes(step_table[t], code);
      sum = hn::IfThenElse(hn::Gt(l.d, table_start[t]), from_t, sum);
    }
    for (size_t s = 0; s < kMaxSteps; ++s) {
      const auto moved = hn::TableLookupLanes(sum, hn::IndicesFromVec(di, back[s]));
      sum = hn::IfThenElse(tail[s], hn::Add(sum, moved), sum);
    }
    const auto packed = hn::Add(sum, bias);
    l.x = hn::Add(hn::And(packed, field), bx);
    l.y = hn::Add(hn::And(hn::ShiftRight<10>(packed), field), by);
    l.z = hn::Add(hn::ShiftRight<20>(packed), bz);
    l.normal = hn::And(hn::BitCast(di, hn::TableLookupBytesOr0(hn::BitCast(dbytes, e), normal_bytes)),
                       normal_bits);
    l.colour = hn::ShiftRight<16>(e);  // b2; the narrowing drops the junk byte
    return l;
  };
  // Every value is in range (int16 by the caller's guarantee), so the
  // narrowing keeps the low bits: one permute per store on AVX-512.
  const auto i16 = [&](V v) HWY_ATTR { return hn::BitCast(di16, hn::TruncateTo(du16, hn::BitCast(du, v))); };
  const auto u16 = [&](V v) HWY_ATTR { return hn::TruncateTo(du16, hn::BitCast(du, v)); };
  const auto u8 = [&](V v) HWY_ATTR { return hn::TruncateTo(du8, hn::BitCast(du, v)); };

  // Each vector reads 4N + 2 bytes from entry i.
  const size_t whole = readable < 4 * N + 2 ? 0 : std::min(count / N, ((readable - 4 * N - 2) / 3) / N + 1);
  size_t i = 0;
  for (; i < whole * N; i += N) {
    const Lanes l = decode(i);
    if (!hn::AllFalse(di, hn::Gt(l.d, stop))) break;
    bx = hn::Sub(hn::TableLookupLanes(l.x, idx_last), unbias);
    by = hn::Sub(hn::TableLookupLanes(l.y, idx_last), unbias);
    bz = hn::Sub(hn::TableLookupLanes(l.z, idx_last), unbias);
    hn::StoreU(i16(l.x), di16, ox + i);
    hn::StoreU(i16(l.y), di16, oy + i);
    hn::StoreU(i16(l.z), di16, oz + i);
    hn::StoreU(u16(l.normal), du16, on + i);
    hn::StoreU(u8(l.colour), du8, oc + i);
    hn::StoreU(u8(l.d), du8, od + i);
  }
  pos = {hn::GetLane(bx) + kFieldBias, hn::GetLane(by) + kFieldBias, hn::GetLane(bz) + kFieldBias};
  // The vector that holds the chain's STOP (or its last entries): its lanes
  // before the first code >= 26, and within count, stored under a mask
  // instead of walking them one by one (each chain ends in one; VI.cvr has
  // ~150 chains). Only where the 4N + 2 bytes it reads are readable.
  if (i < count && readable - 3 * i >= 4 * N + 2) {
    const Lanes l = decode(i);
    const intptr_t first_stop = hn::FindFirstTrue(di, hn::Gt(l.d, stop));
    const size_t k = std::min(count - i, first_stop >= 0 ? size_t(first_stop) : N);
    if (k > 0) {
      hn::BlendedStore(i16(l.x), hn::FirstN(di16, k), di16, ox + i);
      hn::BlendedStore(i16(l.y), hn::FirstN(di16, k), di16, oy + i);
      hn::BlendedStore(i16(l.z), hn::FirstN(di16, k), di16, oz + i);
      hn::BlendedStore(u16(l.normal), hn::FirstN(du16, k), du16, on + i);
      hn::BlendedStore(u8(l.colour), hn::FirstN(du8, k), du8, oc + i);
      hn::BlendedStore(u8(l.d), hn::FirstN(du8, k), du8, od + i);
      pos = {hn::ExtractLane(l.x, k - 1), hn::ExtractLane(l.y, k - 1), hn::ExtractLane(l.z, k - 1)};
      i += k;
    }
  }
  const WalkOut rest{out.x + i, out.y + i, out.z + i, out.normal + i, out.colour + i, out.dir + i};
  return i + walk_run_scalar(src + 3 * i, count - i, readable - 3 * i, pos, rest);
#endif
}

// NOLINTNEXTLINE(google-readability-namespace-comments)
}  // namespace HWY_NAMESPACE
}  // namespace cvrsplat::core
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cvrsplat::core {
HWY_EXPORT(WalkRunSimd);

size_t walk_run_simd(const uint8_t* src, size_t count, size_t readable, WalkPos& pos,
                     const WalkOut& out) {
  return HWY_DYNAMIC_DISPATCH(WalkRunSimd)(src, count, readable, pos, out);
}
}  // namespace cvrsplat::core
#endif
