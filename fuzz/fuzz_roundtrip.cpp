// libFuzzer target: encode(decode(x)) decodes to the same content — the
// distinct voxels (position, normal, colour) of every object and LOD, the
// palette, shade table, MATERIAL and animation.
// Cap, so that one input costs well under a millisecond (the chain planner
// costs microseconds per voxel under ASan+UBSan+coverage): each LOD block is encoded
// with its first kMaxBlockVoxels voxels only (the decoded model is truncated
// the same way before the compare); the decoder still reads every voxel.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <utility>
#include <vector>

#include "core/cvr_read.h"
#include "core/cvr_write.h"

namespace {
using namespace cvrsplat::core;

// Each voxel as (x, y, z, normal packed in 64 bits; colour): a cheaper sort key than a tuple.
std::vector<std::pair<uint64_t, uint8_t>> distinct(const Voxels& v) {
  std::vector<std::pair<uint64_t, uint8_t>> out(v.size());
  for (size_t i = 0; i < v.size(); ++i)
    out[i] = {uint64_t(uint16_t(v.x[i])) << 48 | uint64_t(uint16_t(v.y[i])) << 32 |
                  uint64_t(uint16_t(v.z[i])) << 16 | v.normal[i],
              v.colour[i]};
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Bitwise, so NaN payloads must survive too; empty tracks have null data().
bool same_floats(const void* a, const void* b, size_t n) { return n == 0 || std::memcmp(a, b, n) == 0; }

bool same(const Model& a, const Model& b) {
  if (a.palette != b.palette || a.shade != b.shade || a.frames != b.frames) return false;
  if (a.material.has_value() != b.material.has_value()) return false;
  if (a.material && a.material->table != b.material->table) return false;
  if (a.objects.size() != b.objects.size()) return false;
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const auto &oa = a.objects[i], &ob = b.objects[i];
    if (oa.name != ob.name || oa.lods.size() != ob.lods.size()) return false;
    for (size_t k = 0; k < oa.lods.size(); ++k)
      if (distinct(oa.lods[k].voxels) != distinct(ob.lods[k].voxels)) return false;
    if (oa.anim.flags != ob.anim.flags) return false;
    if (oa.anim.location.size() != ob.anim.location.size() ||
        !same_floats(oa.anim.location.data(), ob.anim.location.data(), oa.anim.location.size() * 12))
      return false;
    if (oa.anim.matrix.size() != ob.anim.matrix.size() ||
        !same_floats(oa.anim.matrix.data(), ob.anim.matrix.data(), oa.anim.matrix.size() * 36))
      return false;
  }
  return true;
}
}  // namespace

constexpr size_t kMaxBlockVoxels = 64;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto m = read_cvr(std::span<const uint8_t>(data, size), "fuzz");
  if (!m) return 0;
  // The writer rebuilds the chains from the voxels (keep_chains off), so the
  // decoded chains need not match the truncated voxels.
  for (auto& o : m->objects)
    for (auto& b : o.lods)
      if (b.voxels.size() > kMaxBlockVoxels) b.voxels.resize(kMaxBlockVoxels);
  auto bytes = write_cvr(*m);
  if (!bytes) return 0;  // models the writer refuses (e.g. starts outside int16) are errors, fine
  auto back = read_cvr(*bytes, "fuzz-roundtrip");
  if (!back || !same(*m, *back)) __builtin_trap();
  return 0;
}
