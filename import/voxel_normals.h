// cvrsplat::import — surface voxels of a solid grid and their normals.
//
// surface_voxels keeps the filled cells with at least one empty 6-neighbour
// (cells outside the grid count as empty), in x-fastest order, as the game's
// models are hollow shells (cvr-format §2).
//
// Normal method: the outside is found by a 6-connected
// flood fill from beyond the grid. A surface voxel's normal is the normalised
// sum of the unit directions from it to every outside cell within Euclidean
// radius R (default 3). On a flat face farther than R from its edges the
// outside cells form a symmetric half-ball, so the sum is exactly the face
// normal and the code is constant; at edges and on curves the directions
// blend smoothly. Where the sum nearly cancels (thin plates, outside on both
// sides: |sum| < 0.2 · count) the normal is the principal axis of the same
// directions (their scatter matrix), which is sign-free like the game's codes.
// A voxel that sees no outside cell (it only borders an enclosed cavity) uses
// the empty cells instead. Components are snapped to 2^-20 so that symmetric
// sums give exact axes. A radius below 0 counts as 0. Cost O(grid) for the
// flood fill plus O(surface · R³); the scatter matrix is only built for the
// voxels whose sum nearly cancels.
#pragma once

#include <cstdint>
#include <vector>

#include "core/model.h"

namespace cvrsplat::import {

struct VoxelGrid {
  int sx = 0, sy = 0, sz = 0;
  std::vector<uint8_t> filled;  // sx*sy*sz, x fastest
  bool at(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < sx && y < sy && z < sz &&
           filled[(size_t(z) * sy + y) * sx + x] != 0;
  }
};

struct SurfaceVoxel {
  int x, y, z;
  core::Vec3f normal;  // unit, grid axes
};

std::vector<SurfaceVoxel> surface_voxels(const VoxelGrid& grid, int radius = 3);

}  // namespace cvrsplat::import
