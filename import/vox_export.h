// cvrsplat::import — .cvr Model → MagicaVoxel .vox plus its sidecar.
//
// export_vox writes a version-200 .vox (docs/vox-export.md):
// - each object with geometry becomes one model of its LOD 0 voxels, on the
//   decoded integer grid, with a .vox point p = (c0, −c1, c2) for voxel c (the
//   inverse of the importer's axes, vox_import.h). A model wider than 256 on
//   an axis (the .vox limit; 16 real objects reach 415) is split into tiles of
//   at most 256, all under the object's group, each placed by its own node;
// - each object's transform node carries its name (made unique with "#k"
//   when names repeat) and its frame-0 placement: the rotation is the signed
//   permutation nearest the frame-0 matrix (in .vox axes), the translation
//   the frame-0 location in the object's voxels, rounded;
// - objects hidden in frame 0 (flag 0x80) sit under a group whose transform
//   node is marked _hidden;
// - the palette is the file's own: .vox index = colour + 1, RGBA entry i =
//   palette[i]. Colour 255 has no index (0 is reserved): its voxels get index
//   255 and the sidecar lists their positions, which restores them.
// Everything else goes into the sidecar (cvr_meta.h). Errors: no object with
// geometry (animation-only files: a .vox needs a model), a repeated LOD
// 0 position with another normal or colour (no position table can hold it), a
// non-finite float, a translation beyond ±2^24 voxels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/result.h"
#include "import/cvr_meta.h"

namespace cvrsplat::import {

struct VoxExport {
  std::vector<uint8_t> vox;
  CvrMeta meta;
  size_t models = 0;  // .vox models written (tiles counted)
};

core::Result<VoxExport> export_vox(const core::Model& model);

// The sidecar path for a .vox: UNIT.vox → UNIT.cvrmeta.json (same folder).
std::string meta_path_for(const std::string& vox_path);

}  // namespace cvrsplat::import
