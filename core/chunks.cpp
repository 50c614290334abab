#include "core/chunks.h"

namespace cvrsplat::core {

std::string_view tag_name(uint32_t tag) {
  switch (tag) {
    case kTagFile: return "FILE";
    case kTagVersion: return "VERSION";
    case kTagDbName: return "DB_NAME";
    case kTagPaletteContainer: return "PALETTE_CONTAINER";
    case kTagPaletteName: return "PALETTE_NAME";
    case kTagPaletteData: return "PALETTE_DATA";
    case kTagMaterial: return "MATERIAL";
    case kTagSceneContainer: return "SCENE_CONTAINER";
    case kTagSceneName: return "SCENE_NAME";
    case kTagObjectCounter: return "OBJECT_COUNTER";
    case kTagFrameCounter: return "FRAME_COUNTER";
    case kTagObjectContainer: return "OBJECT_CONTAINER";
    case kTagObjectName: return "OBJECT_NAME";
    case kTagGeometryContainer: return "GEOMETRY_CONTAINER";
    case kTagVoxelObject: return "VOXEL_OBJECT";
    case kTagAllocHint: return "ALLOC_HINT";
    case kTagAnimationContainer: return "ANIMATION_CONTAINER";
    case kTagObjectFlag: return "OBJECT_FLAG";
    case kTagObjectLocation: return "OBJECT_LOCATION";
    case kTagObjectMatrix: return "OBJECT_MATRIX";
    default: return "UNKNOWN";
  }
}

// §1.1: containers hold only child chunks.
bool is_container(uint32_t tag) {
  switch (tag) {
    case kTagFile:
    case kTagPaletteContainer:
    case kTagSceneContainer:
    case kTagObjectContainer:
    case kTagGeometryContainer:
    case kTagAnimationContainer: return true;
    default: return false;
  }
}

bool is_string_chunk(uint32_t tag) {
  return tag == kTagDbName || tag == kTagPaletteName || tag == kTagSceneName ||
         tag == kTagObjectName;
}

}  // namespace cvrsplat::core
