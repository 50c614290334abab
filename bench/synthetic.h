// Synthetic .cvr bytes for benchmarks: one object whose single plain chain
// walks a serpentine through a box, so voxel count and stream shape are
// controlled exactly (every step is a legal 26-neighbour move).
#pragma once

#include <cstdint>
#include <vector>

namespace cvrsplat::bench {

// A file with `voxels` voxels (>= 1) at units_per_voxel `upp`.
std::vector<uint8_t> serpentine_cvr(uint32_t voxels, float upp = 2.0f);

}  // namespace cvrsplat::bench
