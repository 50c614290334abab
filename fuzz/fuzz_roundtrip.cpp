// libFuzzer target: encode(decode(x)) decodes to the same content — the
// distinct voxels (position, normal, colour) of every object and LOD, the
// palette, shade table, MATERIAL and animation.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <tuple>
#include <vector>

#include "core/cvr_read.h"
#include "core/cvr_write.h"

namespace {
using namespace cvrsplat::core;

std::vector<std::tuple<int16_t, int16_t, int16_t, uint16_t, uint8_t>> distinct(const Voxels& v) {
  std::vector<std::tuple<int16_t, int16_t, int16_t, uint16_t, uint8_t>> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = {v.x[i], v.y[i], v.z[i], v.normal[i], v.colour[i]};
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

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto m = read_cvr(std::span<const uint8_t>(data, size), "fuzz");
  if (!m) return 0;
  auto bytes = write_cvr(*m);
  if (!bytes) return 0;  // models the writer refuses (e.g. starts outside int16) are errors, fine
  auto back = read_cvr(*bytes, "fuzz-roundtrip");
  if (!back || !same(*m, *back)) __builtin_trap();
  return 0;
}
