// Writes the synthetic golden inputs (tests/golden_inputs.h) into a folder:
//   make_golden_inputs golden/inputs
// Run it after changing the encoder, the importer or the fixtures; the writer
// tests fail while the committed files differ from what this builds.
#include <cstdio>

#include "core/cvr_write.h"
#include "io/atomic_file.h"
#include "tests/golden_inputs.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_golden_inputs OUT_DIR\n");
    return 2;
  }
  for (const auto& g : cvrsplat::test::golden_inputs()) {
    cvrsplat::core::WriteStats st;
    const std::string path = std::string(argv[1]) + "/" + g.file;
    auto bytes = cvrsplat::core::write_cvr(g.model, {}, &st);
    auto ok = bytes ? cvrsplat::io::write_file_atomic(path, *bytes) : cvrsplat::core::Status(bytes.error());
    if (!ok) {
      std::fprintf(stderr, "%s\n", ok.error().to_string().c_str());
      return 1;
    }
    std::printf("%-16s %7zu bytes", g.file.c_str(), st.bytes);
    for (const auto& b : st.blocks)
      std::printf("  [obj %zu lod %zu: %zu voxels, %zu groups]", b.object, b.lod, b.voxels, b.groups);
    std::printf("\n");
  }
  return 0;
}
