// libFuzzer target: .cvr decode and the chunk-tree listing on arbitrary bytes.
// Any crash, leak or sanitizer report is a finding; errors are expected.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/cvr_read.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  auto m = cvrsplat::core::read_cvr(bytes, "fuzz");
  if (m) {
    // Decoded models keep their invariants: chains index inside the voxels.
    for (const auto& o : m->objects)
      for (const auto& b : o.lods)
        for (const auto& c : b.chains)
          if (uint64_t(c.first) + c.count > b.voxels.size()) __builtin_trap();
  }
  (void)cvrsplat::core::chunk_tree(bytes, "fuzz");
  return 0;
}
