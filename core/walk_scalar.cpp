// The scalar reference walk (cvr-format §2) and the kernel selection point.
#include "core/walk.h"

#include "core/model.h"

namespace cvrsplat::core {
namespace {

// The position is kept packed as one integer, X + Y·2^21 + Z·2^42 with each
// coordinate biased by 2^20, so a step is one table load and one add; the
// caller's int16 guarantee keeps every biased field inside [0, 2^21).
constexpr int64_t kBias = int64_t(1) << 20;
constexpr int64_t kMask = (int64_t(1) << 21) - 1;

const std::array<int64_t, 26>& packed_steps() {
  static const std::array<int64_t, 26> t = [] {
    std::array<int64_t, 26> out{};
    const auto& s = direction_steps();
    for (int d = 0; d < 26; ++d)
      out[d] = int64_t(s[d].dx) + int64_t(s[d].dy) * (int64_t(1) << 21) +
               int64_t(s[d].dz) * (int64_t(1) << 42);
    return out;
  }();
  return t;
}

}  // namespace

size_t walk_run_scalar(const uint8_t* src, size_t count, size_t /*readable*/, WalkPos& pos,
                       const WalkOut& out) {
  const int64_t* steps = packed_steps().data();
  int64_t p = (pos[0] + kBias) + ((pos[1] + kBias) << 21) + ((pos[2] + kBias) << 42);
  size_t i = 0;
  for (; i < count; ++i, src += 3) {
    const uint8_t b0 = src[0];
    const uint32_t d = b0 >> 3;
    if (d >= uint32_t(kDirStop)) break;
    p += steps[d];
    out.x[i] = int16_t(int32_t(p & kMask) - int32_t(kBias));
    out.y[i] = int16_t(int32_t((p >> 21) & kMask) - int32_t(kBias));
    out.z[i] = int16_t(int32_t(p >> 42) - int32_t(kBias));
    out.normal[i] = uint16_t(((b0 & 7) << 8) | src[1]);
    out.colour[i] = src[2];
    out.dir[i] = uint8_t(d);
  }
  pos = {int32_t(p & kMask) - int32_t(kBias), int32_t((p >> 21) & kMask) - int32_t(kBias),
         int32_t(p >> 42) - int32_t(kBias)};
  return i;
}

// The one selection point between the kernels.
size_t walk_run(const uint8_t* src, size_t count, size_t readable, WalkPos& pos, const WalkOut& out) {
#if CVRSPLAT_FORCE_SCALAR
  return walk_run_scalar(src, count, readable, pos, out);
#else
  return walk_run_simd(src, count, readable, pos, out);
#endif
}

}  // namespace cvrsplat::core
