// cvrsplat::core — chunk tags of the Caviar format (docs/cvr-format.md §1.1).
// Shared by the reader, the writer and `info`.
#pragma once

#include <cstdint>
#include <string_view>

namespace cvrsplat::core {

enum Tag : uint32_t {
  kTagFile = 0x00525643,            // "CVR\0"
  kTagVersion = 0x01000000,
  kTagDbName = 0x02000000,
  kTagPaletteContainer = 0x03000000,
  kTagPaletteName = 0x01010000,
  kTagPaletteData = 0x01020000,
  kTagMaterial = 0x01030000,
  kTagSceneContainer = 0x04000000,
  kTagSceneName = 0x04010000,
  kTagObjectCounter = 0x04020000,
  kTagFrameCounter = 0x04030000,
  kTagObjectContainer = 0x04040000,
  kTagObjectName = 0x04040100,
  kTagGeometryContainer = 0x04040200,
  kTagVoxelObject = 0x04040201,
  kTagAllocHint = 0x04040202,       // u32 allocation-size hint; accepted and ignored
  kTagAnimationContainer = 0x04040300,
  kTagObjectFlag = 0x04040301,
  kTagObjectLocation = 0x04040302,
  kTagObjectMatrix = 0x04040303,
};

inline constexpr uint32_t kChunkHeader = 8;
inline constexpr uint32_t kPaletteDataSize = 6914;   // 2 + 768 + 6144 (§1.1)
inline constexpr uint32_t kShadeOffset = 0x302;
inline constexpr uint32_t kMaterialSize = 12292;     // 4-byte prefix + u16[24][256]
inline constexpr uint32_t kVoxelHeaderSize = 0x2A;
inline constexpr uint32_t kJumpHeaderSize = 32;
inline constexpr uint32_t kBlockPadding = 5;

// Name as the seed text's appendix spells it, or "UNKNOWN".
std::string_view tag_name(uint32_t tag);
bool is_container(uint32_t tag);
bool is_string_chunk(uint32_t tag);

}  // namespace cvrsplat::core
