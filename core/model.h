// cvrsplat::core — the decoded Caviar (.cvr) model.
//
// Plain data, decoded once and then read by everything else (renderer,
// writer, info). Field meanings follow docs/cvr-format.md §1 (chunks), §1.3
// (VOXEL_OBJECT) and §2 (the walk). Voxels are kept in stream order as
// structure-of-arrays; each LOD block also keeps its chains (jump groups or
// the single plain chain) so a renderer can re-walk the direction codes in
// fixed point exactly as the game does. Nothing here knows about pixels.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/arena.h"
#include "core/shared_table.h"

namespace cvrsplat::core {

using Vec3s = std::array<int16_t, 3>;  // file order c0, c1, c2
using Vec3f = std::array<float, 3>;
using Mat3f = std::array<float, 9>;    // row-major, p_i = sum_j m[3i+j] q_j

inline constexpr int kLevels = 24;      // shade levels, 0 darkest (§1.1)
inline constexpr int kColours = 256;
inline constexpr int kDirStop = 26;     // direction code 26 = STOP (§2)

// VOXEL_HEADER flag bits (§1.3).
inline constexpr uint32_t kFlagNextLod = 1;     // a coarser LOD header follows at +0x0C
inline constexpr uint32_t kFlagJumpGroups = 2;  // jump groups follow the header
inline constexpr uint32_t kFlagSubBlocks = 4;   // never seen; unsupported
inline constexpr uint32_t kFlagStop = 8;        // each group/chain ends with a STOP entry

// Voxels of one LOD block in stream order, STOP entries left out.
// dir is the direction code (0..25) of the step taken *before* plotting.
struct Voxels {
  PodArray<int16_t> x, y, z;   // c0, c1, c2
  PodArray<uint16_t> normal;   // 11-bit code 0..2047 (§3.1)
  PodArray<uint8_t> colour;    // material index into shade[level][colour]
  PodArray<uint8_t> dir;       // 0..25

  size_t size() const { return x.size(); }
  void reserve(size_t n);
  void resize(size_t n);
  void clear();
};

// One walk: a jump group, or the whole plain chain of a block without groups.
struct Chain {
  Vec3s origin{};        // jump group origin G (0 for a plain chain)
  Vec3s bbox_min{};      // group bbox minimum relative to G (plain chain: block bbox)
  Vec3s bbox_extent{};   // group bbox extent (plain chain: block bbox)
  Vec3s start{};         // absolute position before the first step
  uint32_t entries = 0;  // declared entry count, STOP included when present
  uint32_t first = 0;    // index of its first voxel in Voxels
  uint32_t count = 0;    // voxels plotted (entries minus STOPs)
  uint32_t header_offset = 0;  // byte offset of the jump header in the file (0 for plain)
};

struct LodBlock {
  // User-provided, as Object's: the decoder's emplace_back then runs the
  // initialisers only, not a zero fill of the whole block first.
  LodBlock() {}  // NOLINT(modernize-use-equals-default)
  uint32_t flags = 0;
  uint32_t size = 0;            // +0x04: bytes from this header to the payload end
  float units_per_voxel = 1.f;  // +0x08
  uint32_t next_offset = 0;     // +0x0C
  uint32_t last_byte = 0;       // +0x10
  Vec3s bbox_extent{};          // +0x14
  Vec3s bbox_min{};             // +0x1A
  Vec3s start{};                // +0x20 chain start (plain chains)
  uint32_t declared_count = 0;  // +0x26 (meaning depends on flags, §1.3)
  uint64_t file_offset = 0;     // absolute offset of the header
  PodArray<Chain> chains;       // jump groups in file order, or one plain chain
  Voxels voxels;

  bool jump_groups() const { return (flags & kFlagJumpGroups) != 0; }
  // Whether the voxels' bounding box equals [bbox_min, bbox_min + extent - 1].
  bool fills_bbox() const;
  // How many leading chains the game draws (engine-details §7): jump groups
  // are drawn while the running sum of the drawn groups' entry counts (STOP
  // included) is below declared_count. A plain chain is always drawn.
  size_t chains_drawn_by_engine() const;
};

struct Animation {
  PodArray<uint8_t> flags;     // per frame; bit 0x80 hides the object
  PodArray<Vec3f> location;    // per frame, scene units
  PodArray<Mat3f> matrix;      // per frame, row-major
};

struct Object {
  // User-provided, so that value-initialisation (the decoder's emplace_back)
  // runs only the member initialisers instead of zeroing all of it first.
  Object() {}  // NOLINT(modernize-use-equals-default)
  std::string name;
  std::vector<LodBlock> lods;  // empty: no geometry
  Animation anim;
  bool has_animation = false;
};

struct Material {
  Material() {}  // NOLINT(modernize-use-equals-default): no zero fill before the table's own
  uint16_t count = 0;     // prefix u16 #1 (always last-first+1 in real files)
  uint16_t unknown = 0;   // prefix u16 #2, meaning unknown (§5.5)
  std::array<uint16_t, kLevels * kColours> table{};  // X1R5G5B5, [level][colour]
};

struct UnknownChunk {
  uint32_t tag = 0;
  uint32_t size = 0;
  uint64_t offset = 0;
};

// Storage (core/arena.h): a decoded Model's voxel arrays, chains and
// animation tracks are views into its `arena` (one block, sized from the
// input); a Model built by code owns them array by array. Either way the
// arrays live as long as the Model, and moving the Model keeps them valid.
// Copying a Model or an Object deep-copies: the copy owns its arrays. A part
// *moved* out of a decoded Model still views that Model's arena, so it must
// not outlive it (copy it instead).
//
// The palette and shade tables (core/shared_table.h) are shared, not owned
// one per Model: decoded from bytes the caller gives up or shares
// (read_cvr's vector and shared_ptr overloads, load_cvr), they view
// PALETTE_DATA in those bytes and keep them alive (the whole input, until
// the last Model or table viewing it is gone); decoded from a span, they
// share one copy of the tables. Copies share them too. Writing a table
// (builders, importers) gives it a copy of its own first, so the input
// bytes are never written.
struct Model {
  using PaletteTable = std::array<std::array<uint8_t, 3>, kColours>;  // RGB
  using ShadeTable = std::array<uint8_t, kLevels * kColours>;         // [level][colour] -> palette index
  // User-provided, as Object's: value-initialising the decoder's Result
  // then runs the member initialisers only, not a zero fill of the ~13 KiB
  // that an absent MATERIAL takes (a tenth of a small file's decode).
  Model() {}  // NOLINT(modernize-use-equals-default)
  Arena arena;  // first, so that it is destroyed after the arrays that view it
  float version = 10.1f;
  std::string db_name;
  std::string palette_name;
  std::string scene_name;
  // False when a decoded file had no PALETTE_DATA: its palette and shade
  // table are then all zero (every voxel black), which callers warn about.
  bool has_palette = true;
  uint8_t first_index = 10;
  uint8_t last_index = 245;
  SharedTable<PaletteTable> palette;  // all zero in Model()
  SharedTable<ShadeTable> shade;      // all zero in Model()
  std::optional<Material> material;
  uint32_t declared_objects = 0;  // OBJECT_COUNTER
  uint32_t frames = 0;            // FRAME_COUNTER
  std::vector<Object> objects;
  std::vector<UnknownChunk> unknown_chunks;  // skipped, listed for `info`

  uint8_t shade_at(int level, int colour) const { return shade[level * kColours + colour]; }
};

// Direction code d (0..25) -> step in file order (§2).
struct Step { int8_t dx, dy, dz; };
const std::array<Step, 26>& direction_steps();

// Normal code n (0..2047) -> unit vector with the corrected axes of §3.1.
const std::array<Vec3f, 2048>& normal_table();

}  // namespace cvrsplat::core
