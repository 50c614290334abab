// The golden-image suite (docs/golden.md): every redistributable
// model of golden/ rendered as a sprite sheet and compared with the
// committed expected files, pixel for pixel, once per kernel variant (the
// scalar reference and every compiled SIMD target the CPU supports).
//
// A case is one input at one zoom in one colour path; its golden is the
// three files `cvrsplat sheet --indexed` writes (NAME.png, NAME_indexed.png,
// NAME.json) under the expected folder beside the input's licence. Checks
// return messages instead of failing, so a test can prove that a changed
// pixel is reported. With CVRSPLAT_UPDATE_GOLDEN=1 the checks rewrite what
// the scalar reference renders differently and say what changed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/render.h"
#include "sheet/sheet.h"
#include "render/view.h"

namespace cvrsplat::test {

struct GoldenCase {
  std::string input;     // relative to the source dir, e.g. golden/inputs/cube.cvr
  std::string expected;  // folder of its golden files, relative to the source dir
  std::string name;      // sheet name = file stem: cube_z0_palette
  int zoom = 0;
  render::ColourPath colour = render::ColourPath::palette;
};

// The cases of one input group ("inputs", "inputs/mmmm", "inputs/floooh",
// "openhv"), sorted: every input at zooms 0 and 16, in both colour paths.
std::vector<GoldenCase> golden_cases(const std::string& group);

struct KernelVariant {
  std::string name;     // "scalar" or the Highway target name
  render::Kernel kernel = render::Kernel::best;
  int64_t target = 0;   // hwy target for SetSupportedTargetsForTest; 0 = none
};

// The scalar reference first, then every compiled target the CPU supports.
std::vector<KernelVariant> kernel_variants();

bool update_mode();  // CVRSPLAT_UPDATE_GOLDEN=1

// make_sheet with SPEC drawn by VARIANT (its kernel, and its target selected for the call).
sheet::Sheet make_sheet_with(const render::Scene& scene, sheet::SheetSpec spec,
                              const KernelVariant& variant);

// Renders CASE with each variant and compares it with the golden files in
// EXPECTED_DIR (absolute; the case's own folder when empty). Returns one
// message per failure: the file, the variant, the counts, the first
// differing pixel with both values and where the actual and diff images
// were written (under the build tree). In update mode, first rewrites the
// golden when the scalar render differs and appends a line to CHANGES.
std::vector<std::string> check_golden(const GoldenCase& c, const std::vector<KernelVariant>& variants,
                                      std::vector<std::string>& changes,
                                      const std::string& expected_dir = {});

// Files in the expected folders of GROUP that no case writes (relative paths).
std::vector<std::string> stale_goldens(const std::string& group);

}  // namespace cvrsplat::test
