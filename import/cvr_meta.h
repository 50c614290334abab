// cvrsplat::import — the .cvrmeta.json sidecar of a .cvr → .vox export.
//
// A .vox holds voxel positions, one colour index per voxel and a palette. The
// sidecar holds the rest of the .cvr, so that .vox + sidecar rebuild the file
// exactly: header fields and names, palette entry 255, the shade table and
// MATERIAL, every object in order with its animation tracks for every frame,
// the placement its transform node was given, and every LOD block's header,
// chains and direction codes. LOD 0's normal codes (and the colours as
// exported) are a table keyed by position; coarser blocks keep their normals
// and colours in stream order. Schema "cvrsplat-cvrmeta" version 1, specified
// in docs/vox-export.md.
//
// meta_json writes it (floats as shortest round-trip decimals: exact; a
// non-finite float is an error, JSON has none). parse_meta reads untrusted
// text: every field is checked (type, range, lengths, chains that walk onto
// the table's positions) and a fault is an Error naming the JSON path; sizes
// are bounded by the text's length.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/result.h"

namespace cvrsplat::import {

inline constexpr int kMetaVersion = 1;
inline constexpr const char* kMetaSchema = "cvrsplat-cvrmeta";

// Where an object's model sits in the .vox scene, in .vox axes: a point p of
// the object (p = (c0, −c1, c2) of its voxel c) is at world R·p + T.
struct Placement {
  std::array<int, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // signed permutation, row-major
  std::array<int, 3> translation{};
};

struct ObjectMeta {
  std::string node_name;  // the transform node's _name (object name, made unique)
  Placement placement;
  std::vector<core::Vec3s> colour255;  // LOD 0 positions of colour 255 (.vox index 255)
};

struct CvrMeta {
  // The whole model; LOD 0 colours are the exported ones (the .vox's win on rebuild).
  core::Model model;
  std::vector<ObjectMeta> objects;  // one per model.objects entry
};

core::Result<std::string> meta_json(const CvrMeta& meta);
core::Result<CvrMeta> parse_meta(const std::string& text, const std::string& label = {});

}  // namespace cvrsplat::import
