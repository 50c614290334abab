// cvrsplat::import — .vox + .cvrmeta.json sidecar → the .cvr Model.
//
// rebuild_from_vox takes the header, tables, objects, animation and LOD
// blocks from the sidecar and the voxels and palette (entries 0–254) from the
// .vox. Each shape instance belongs to the object whose transform node name
// it inherits (vox_export.h); its voxels go back to the object's grid through
// the inverse of the placement stored in the sidecar (so moving a node in the
// editor moves the voxels within the object; the animation tracks stay).
// Per object, with S0 its LOD 0 positions:
// - same positions: the sidecar's chains, direction codes and normal codes,
//   the .vox colours. Unedited, the Model equals the exported one.
// - otherwise LOD 0 keeps every chain run whose voxels all remain, in order
//   (a removed voxel splits its chain: the rest starts a new jump group at
//   the removed position), and voxels at new positions follow as new jump
//   groups (plan_chains) before the groups the game never drew. A kept
//   position keeps its normal code; a new one gets the importer's normal
//   (voxel_normals.h over the edited grid; a cell with no empty 6-neighbour
//   takes a kept 6-neighbour's code). +0x26 is set so exactly the drawn
//   groups are drawn.
// - no voxels left: the object keeps its animation and loses its geometry.
// Coarser LODs stay as stored, except that a colour whose every LOD 0 voxel
// was recoloured to one new colour is recoloured in them too.
// Errors: an instance whose node name is not a sidecar object, a voxel of
// index 0, a point outside int16 after the inverse placement, a .vox without
// RGBA, more than kMaxRebuildVoxels placed voxels or an edited object grid of
// more than kMaxEditCells cells.
#pragma once

#include <string>

#include "core/model.h"
#include "core/result.h"
#include "import/cvr_meta.h"
#include "import/vox_import.h"

namespace cvrsplat::import {

inline constexpr size_t kMaxRebuildVoxels = size_t(1) << 24;
inline constexpr size_t kMaxEditCells = size_t(1) << 26;

core::Result<core::Model> rebuild_from_vox(const VoxScene& scene, const CvrMeta& meta);

}  // namespace cvrsplat::import
