// cvrsplat::import — MagicaVoxel .vox → Model.
//
// parse_vox reads versions 150 and 200 (ephtracy/voxel-model's spec): the
// SIZE/XYZI pairs (model id = their order), RGBA (colour i → palette index
// i+1; the spec's default palette when RGBA is absent) and the scene graph
// (nTRN/nGRP/nSHP: translations and rotations of frame 0, composed from the
// root). Every other chunk (MATL, MATT, LAYR, rOBJ, rCAM, NOTE, IMAP, PACK…)
// is skipped by its sizes. Every read is bounds-checked; bad input is an Error.
//
// model_from_vox makes one object per shape instance (one per model when the
// file has no scene graph), keeps only surface voxels (voxel_normals.h, normals
// from geometry) and builds palette, shade table and optionally MATERIAL
// (shade_palette.h). Axes: a .vox world point (x, y, z), z up, becomes
// c = (x, −y, z): c2 is up, c0 (screen right) is +x, and the −y side — the
// side MagicaVoxel's front view shows — faces +c1, the game's forward, which
// points at the camera at facing 0, so the sprite looks like that front view
// without mirroring. rotate turns the result by quarter turns about c2,
// (c0, c1) → (−c1, c0) each: the same turn as the game's facing rotation
// Rz(k·45°) for k = 2·rotate (cvr-format §4.4). The whole scene is then shifted so that its
// bounding box is centred in c0/c1 (min = −floor(extent/2), as the real files)
// and sits on c2 = 0. Voxel positions carry the placement; every object gets
// one animation frame with location 0, identity matrix and flag 0.
//
// Caps (README "Reliability"), each an Error naming it, checked before the
// work it bounds: the scene graph may not contain a cycle, nest deeper than
// kMaxVoxDepth, expand to more than kMaxVoxNodeVisits node visits or make
// more than kMaxVoxInstances instances; translations (and their sums along a
// path) stay within ±kMaxVoxTranslation; the models in use may span at most
// kMaxVoxCells grid cells (each model's voxel box, not its declared SIZE:
// the cost follows the voxels) and the instances place at most kMaxVoxVoxels
// surface voxels.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/result.h"
#include "import/shade_palette.h"

namespace cvrsplat::import {

inline constexpr int kMaxVoxInstances = 4096;            // objects of the .cvr; the game's have <= 58
inline constexpr int kMaxVoxDepth = 64;                  // scene-graph levels
inline constexpr uint64_t kMaxVoxNodeVisits = 1 << 20;   // scene-graph walk steps
inline constexpr int64_t kMaxVoxTranslation = 1 << 24;   // far beyond int16 coordinates, far below int overflow
inline constexpr uint64_t kMaxVoxCells = uint64_t(1) << 26;   // four full 256^3 models
inline constexpr uint64_t kMaxVoxVoxels = uint64_t(1) << 22;  // placed surface voxels

struct VoxModel {
  int sx = 0, sy = 0, sz = 0;
  std::vector<std::array<uint8_t, 4>> voxels;  // x, y, z, colour index 1..255
};
struct VoxInstance {
  int model = 0;
  std::array<int, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major
  std::array<int, 3> translation{};                       // of the model's centre floor(size/2)
  std::string name;
};
struct VoxScene {
  int version = 0;
  std::vector<VoxModel> models;
  std::array<Rgb8, 256> palette{};  // index 0 unused
  bool has_rgba = false;
  std::vector<VoxInstance> instances;
};

struct VoxImportOptions {
  float units_per_voxel = 0;  // 0: 200 / the largest extent (real units span ~200 units)
  int lods = 1;               // LOD levels, each 1.3x coarser
  bool material = false;      // also write MATERIAL
  std::string name = "vox";   // DB, palette and scene name; objects are NAME_k unless named
  int rotate = 0;             // quarter turns about c2
  int normal_radius = 3;
};

// The spec's default palette (index 0 = transparent black).
const std::array<Rgb8, 256>& vox_default_palette();

core::Result<VoxScene> parse_vox(std::span<const uint8_t> bytes, const std::string& label = {});
core::Result<core::Model> model_from_vox(const VoxScene& scene, const VoxImportOptions& options);
// parse_vox + model_from_vox; errors name LABEL.
core::Result<core::Model> vox_model(std::span<const uint8_t> bytes, const std::string& label,
                                    const VoxImportOptions& options);
// read_file_bytes ("-" is standard input, labelled "<stdin>") + vox_model.
core::Result<core::Model> load_vox(const std::string& path, const VoxImportOptions& options);

}  // namespace cvrsplat::import
