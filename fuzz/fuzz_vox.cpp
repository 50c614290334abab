// libFuzzer target: .vox import (parse, surface, normals, palette) and the
// write → decode of what it makes. Findings: crashes, leaks, sanitizer
// reports, or a converted model that does not decode back.
// Caps, so that one input stays cheap: the declared volume of all models at
// most kMaxVolume cells (the surface pass is linear in it); at most
// kMaxVoxels voxels in all models, the fewest that still let an input use
// more than 236 colours, so every palette path (exact entries, pinned inputs
// with k-means, k-means alone, dropped colours mapped to kept ones) stays
// reachable while the palette and normal work per input stays small (without
// it: ~500 exec/s; with it: ~1,600, same coverage in 40 s); and each LOD block
// encoded with its first kMaxBlockVoxels voxels only (the chain planner costs
// microseconds per voxel under ASan+UBSan+coverage; fuzz_roundtrip has the same cap).
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "import/vox_import.h"

constexpr uint64_t kMaxVolume = 1u << 16;  // e.g. 40x40x40
constexpr uint64_t kMaxVoxels = 256;
constexpr size_t kMaxBlockVoxels = 64;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cvrsplat::core;
  namespace import = cvrsplat::import;
  auto scene = import::parse_vox(std::span<const uint8_t>(data, size), "fuzz");
  if (!scene) return 0;
  uint64_t volume = 0, voxels = 0;
  for (const auto& m : scene->models) {
    volume += uint64_t(m.sx) * m.sy * m.sz;
    voxels += m.voxels.size();
  }
  if (volume > kMaxVolume || voxels > kMaxVoxels) return 0;
  import::VoxImportOptions opt;
  opt.normal_radius = 2;
  auto model = import::model_from_vox(*scene, opt);
  if (!model) return 0;
  for (auto& o : model->objects)  // chains are rebuilt from the voxels by the writer
    for (auto& b : o.lods)
      if (b.voxels.size() > kMaxBlockVoxels) b.voxels.resize(kMaxBlockVoxels);
  auto bytes = write_cvr(*model);
  if (!bytes) return 0;
  auto back = read_cvr(*bytes, "fuzz-roundtrip");
  if (!back) __builtin_trap();  // the writer produced a file the reader rejects
  return 0;
}
