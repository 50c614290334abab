// The redistributable test models of golden/inputs/, built in code from
// synthetic voxel scenes through the .vox import path (import/vox_import.h) and
// written by core::write_cvr. tests/make_golden_inputs writes them; the writer
// tests check that the committed files equal what this code builds now.
#pragma once

#include <string>
#include <vector>

#include "core/model.h"

namespace cvrsplat::test {

struct GoldenInput {
  std::string file;  // name in golden/inputs/
  std::string what;  // one line for golden/inputs/README.md
  core::Model model;
};

// cube.cvr, sphere.cvr, islands.cvr (jump groups), sphere_lods.cvr (5-level
// LOD chain), turret.cvr (3 objects, 8 frames, a part hidden in frames 0–3).
std::vector<GoldenInput> golden_inputs();

}  // namespace cvrsplat::test
