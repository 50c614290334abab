// libFuzzer target: .vox import (parse, surface, normals, palette) and the
// write → decode of what it makes. Findings: crashes, leaks, sanitizer
// reports, or a converted model that does not decode back.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "core/vox_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cvrsplat::core;
  auto scene = parse_vox(std::span<const uint8_t>(data, size), "fuzz");
  if (!scene) return 0;
  // Keep each input cheap: the importer is linear in the declared volume.
  uint64_t volume = 0;
  for (const auto& m : scene->models) volume += uint64_t(m.sx) * m.sy * m.sz;
  if (volume > (1u << 20)) return 0;
  VoxImportOptions opt;
  opt.normal_radius = 2;
  auto model = model_from_vox(*scene, opt);
  if (!model) return 0;
  auto bytes = write_cvr(*model);
  if (!bytes) return 0;
  auto back = read_cvr(*bytes, "fuzz-roundtrip");
  if (!back) __builtin_trap();  // the writer produced a file the reader rejects
  return 0;
}
