// cvrsplat::core — encoding a Model as .cvr bytes (cvr-format.md §1–2).
//
// write_cvr lays out the chunk tree exactly as the real files do: FILE {
// VERSION, DB_NAME, PALETTE_CONTAINER { PALETTE_NAME, PALETTE_DATA,
// MATERIAL if the model has one }, SCENE_CONTAINER { SCENE_NAME,
// OBJECT_COUNTER, FRAME_COUNTER, OBJECT_CONTAINER { OBJECT_NAME,
// GEOMETRY_CONTAINER { VOXEL_OBJECT } if it has LODs, ANIMATION_CONTAINER {
// FLAG, LOCATION, MATRIX } if it has animation } ... } }.
// Each LOD block gets its 0x2A-byte header (flag 1 and the +0x0C link when a
// coarser LOD follows), its chains and 5 zero bytes of padding. Version >=
// 10.05 writes flag 8 (one STOP entry per chain); 10.0 writes none.
//
// By default the chains are rebuilt from the voxel positions (plan_chains):
// one plain chain when a single 26-connected walk covers the block, else jump
// groups (flags 2|8), shortest first and longest last so that the game's
// group-count rule (engine-details §7) reaches every group. With keep_chains
// the model's own chains and direction codes are written as they are, which
// re-creates a decoded real file byte for byte.
//
// OBJECT_COUNTER is the number of objects written. Chunks the decoder skipped
// (Model::unknown_chunks) and the 0x04040202 allocation hint are not written:
// their bytes are not kept. Files are written by the caller
// (io/atomic_file.h write_file_atomic: a fresh O_EXCL temporary, synced,
// renamed), which keeps core free of file output.
//
// Errors (never exceptions): coordinates or chain starts outside int16,
// normal codes > 2047, animation tracks shorter than the frame count, kept
// chains that do not walk onto their voxels.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/result.h"

namespace cvrsplat::core {

struct WriteOptions {
  bool keep_chains = false;  // write the decoded chains/dirs as they are
  // 0: every voxel is written once. N > 0: walks may also be joined through up
  // to N-1 voxels already written, which are plotted again (same position,
  // normal and colour), as the game's exporter did; fewer jump groups, and the
  // decoded voxels then hold those repeats (the set of distinct voxels is the same).
  int bridge_steps = 0;
};

// What the writer did with one LOD block.
struct BlockStats {
  size_t object = 0, lod = 0;
  size_t voxels = 0;
  size_t groups = 0;           // jump groups (0: one plain chain)
  size_t repeats = 0;          // voxels plotted again by bridges
  uint32_t declared = 0;       // the +0x26 value written
  bool count_raised = false;   // +0x26 set to all entries so the game draws every group
};
struct WriteStats {
  std::vector<BlockStats> blocks;
  size_t bytes = 0;
};

Result<std::vector<uint8_t>> write_cvr(const Model& model, const WriteOptions& options = {},
                                       WriteStats* stats = nullptr);

// An order of voxel indices split into walks: within a walk each voxel is a
// 26-neighbour of the one before. Greedy path cover (Warnsdorff: extend to
// the unvisited neighbour with the fewest unvisited neighbours, at both ends
// of the walk, with Pósa rotations when stuck), then short walks spliced
// into longer ones. Repeated positions are separate nodes. With max_bridge
// > 0, walks are joined through at most max_bridge-1 occupied positions
// (WriteOptions::bridge_steps), whose indices then appear again in order.
// Walks are sorted by length, longest last.
struct ChainPlan {
  std::vector<uint32_t> order;
  std::vector<uint32_t> walk_sizes;  // sums to order.size()
};
ChainPlan plan_chains(std::span<const int16_t> x, std::span<const int16_t> y,
                      std::span<const int16_t> z, int max_bridge = 0);

// Rebuilds a block's chains for writing: voxels reordered along the walks,
// dir codes, chain starts, group and block bounding boxes, flags (2 and 8 as
// needed; flag 1 is the writer's) and the +0x26 count. Error if a coordinate
// step leaves int16.
Result<LodBlock> chain_block(const LodBlock& block, bool stop_entries, int bridge_steps = 0,
                             BlockStats* stats = nullptr);

// A coarser copy of a block: units per voxel x factor, each voxel v goes to
// round(v / factor) (the real LOD chains grow by 1.3 per level, cvr-format
// §1.3); a cell takes the normal and colour of the finer voxel nearest its
// centre. Chains are left empty (chain_block builds them).
LodBlock downsample_block(const LodBlock& block, float factor);
// Appends levels-1 coarser LODs to every object with geometry (each from the
// previous level by 1.3x). levels <= 1 leaves the model as it is.
void add_lod_chain(Model& model, int levels);

}  // namespace cvrsplat::core
