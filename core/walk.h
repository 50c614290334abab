// cvrsplat::core — the voxel-stream walk kernels (cvr-format §2).
//
// walk_run decodes a run of 3-byte entries: per entry, move by the step of
// its direction code, then plot (position, 11-bit normal, colour, code) into
// the output arrays at index 0, 1, ... It stops before the first entry whose
// direction code is 26 or more (a STOP, or an invalid code the caller reports)
// or after `count` entries, and returns how many it walked; `pos` becomes the
// position after them. The caller guarantees that no coordinate can leave
// int16 (|start| + count ≤ 32767 per axis) and that `readable` bytes from
// src may be read (≥ 3·count; more lets the vector kernel run to the end).
// Two implementations with one signature and bit-identical results:
// walk_run_scalar, the reference, and walk_run_simd (Highway, dynamic
// dispatch); walk_run is the one place that chooses (scalar when
// CVRSPLAT_FORCE_SCALAR). Nothing here allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace cvrsplat::core {

struct WalkOut {
  int16_t* x;
  int16_t* y;
  int16_t* z;
  uint16_t* normal;
  uint8_t* colour;
  uint8_t* dir;
};

using WalkPos = std::array<int32_t, 3>;

size_t walk_run_scalar(const uint8_t* src, size_t count, size_t readable, WalkPos& pos,
                       const WalkOut& out);
size_t walk_run(const uint8_t* src, size_t count, size_t readable, WalkPos& pos, const WalkOut& out);
#if !CVRSPLAT_FORCE_SCALAR
size_t walk_run_simd(const uint8_t* src, size_t count, size_t readable, WalkPos& pos,
                     const WalkOut& out);
#endif

}  // namespace cvrsplat::core
