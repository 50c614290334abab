// cvrsplat::render — per-view tables, computed once per (scene, spec).
//
// prepare_view does all the float work of a view (engine-details §1–2, §7,
// in float32 as the game stores it): for each drawn object the chosen LOD,
// the projection P and its 24.8 rounding, the 26 integer direction steps, the
// rounded start of every chain the engine draws, the light-level row and the
// colour tables. The splat kernels then only add integers. A PreparedView is
// reusable: preparing into the same one again reuses its storage, so views
// of one model allocate nothing once it has grown.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "render/light_table.h"
#include "render/view.h"

namespace cvrsplat::render {

struct ChainStart {
  int32_t x = 0, y = 0;  // 24.8 scratch-window position before the first step
  uint32_t z = 0;        // 16.16 depth accumulator before the first step
  int16_t pos[3]{};      // voxel position before the first step (file order)
  uint32_t first = 0;    // first voxel index in the LOD's Voxels
  uint32_t count = 0;    // voxels plotted
};

struct PreparedObject {
  const core::LodBlock* lod = nullptr;
  int part = 0, object = 0, lod_index = 0;
  uint32_t slot = 0;           // object_slot(part, object): its place in the scene's stream order
  core::Mat3f matrix{};        // the frame's object matrix M
  core::Vec3f location{};      // the frame's location L, part and view offsets added
  float P[9]{};                // unrounded projection (rows: x px, y px, depth)
  float t[3]{};                // translation, scratch window (+128.5) and depth offset
  int32_t mr[9]{};             // P·256 rounded half away from zero (engine-details §2); the
                               // 26 direction steps are its integer sums (detail/fixed_steps.h)
  bool small = false;          // 1×1 splat (s·upp <= 0.5), else 2×2 (engine-render §3)
  LightAngles light;           // engine light model: the LT row
  const uint8_t* level_of_normal = nullptr;  // [n] -> level 0..23 for n = 0..2047
  const uint8_t* colour_table = nullptr;     // [level·256 + colour] -> palette index
  const uint16_t* rgb555_table = nullptr;    // [level·256 + colour] -> X1R5G5B5
  uint32_t first_chain = 0, chain_count = 0;
  float cover_half_x = 0, cover_half_y = 0;  // cover splat: half the projected cube, px
};

// Bytes a 32-bit gather may read past the end of a level or colour table.
inline constexpr size_t kColourTablePad = 4;

struct PreparedView {
  PreparedView() = default;
  PreparedView(PreparedView&&) noexcept = default;
  PreparedView& operator=(PreparedView&&) noexcept = default;
  // Not copyable: the objects point into this view's own tables below (or a PrepareCache's).
  PreparedView(const PreparedView&) = delete;
  PreparedView& operator=(const PreparedView&) = delete;

  Canvas canvas;
  float scale = 0;
  int origin_x = 0, origin_y = 0;  // destination = scratch pixel + origin (anchor − 128)
  SplatMode splat = SplatMode::engine;
  bool want_rgb555 = false;        // material path: the kernel writes X1R5G5B5 too
  std::vector<PreparedObject> objects;
  std::vector<ChainStart> chains;
  // Storage the objects point into (padded by 4 bytes for 32-bit gathers).
  std::vector<uint8_t> level_tables;   // 2048 (+pad) per object, lambert/flat
  std::vector<uint8_t> colour_tables;  // 6144 (+pad) per part, unless a PrepareCache holds them
  std::vector<uint16_t> rgb555_tables; // 6144 (+pad) per part, material path
};

// The LOD prepare_view draws OBJ (at least one LOD) with at S px per scene
// unit: FORCED when >= 0 (clamped to the chain), else the engine's rule
// (engine-render §4: the coarsest whose voxel is at most √2 px).
int choose_lod(const core::Object& obj, float s, int forced);

// An object's slot: its index among the objects of all parts with a model,
// in scene order — the order the stream is drawn in. first_slots(scene)[P]
// is the slot of part P's first object; its last entry is the slot count.
std::vector<uint32_t> first_slots(const Scene& scene);

// What a view draws an object with at the spec's frame: the frame's matrix
// and location (part and view offsets added, float32 as prepare_view does),
// or nothing when the frame hides it or it has no geometry. Everything else
// prepare_view computes for the object follows from this and the spec's
// facing, scale and light, so two frames with equal poses draw it alike.
struct ObjectPose {
  core::Mat3f matrix{};
  core::Vec3f location{};
  bool operator==(const ObjectPose&) const = default;
};
std::optional<ObjectPose> object_pose(const ScenePart& part, size_t object, const ViewSpec& spec);

// The animation object I of PART takes its poses from: the --anim model's
// object I when it has one, else the model's own; nullptr for none.
const core::Animation* part_animation(const ScenePart& part, size_t i);

class PrepareCache;  // render/prepare_cache.h
class LodBoxes;      // render/extent_bound.h
struct PixelBox;     // render/render.h

// What a caller that prepares many views of one scene may give prepare_view.
struct PrepareHints {
  const std::vector<uint8_t>* only = nullptr;  // one flag per slot: only the flagged objects are prepared
  // object_pose of every slot at the spec, taken instead of computed (a
  // sheet takes them once per column for all its rows).
  const std::vector<std::optional<ObjectPose>>* poses = nullptr;
  PrepareCache* cache = nullptr;  // objects found there are copied, the others prepared and added
  // With BOXES (the scene's), BOUNDS receives object_extent_bound
  // (extent_bound.h) of each object of the view, in order. A cache keeps
  // them with its objects: a view that finds the objects takes their bounds
  // too (a bound is anchor-relative, the canvas does not change it).
  const LodBoxes* boxes = nullptr;
  std::vector<std::optional<PixelBox>>* bounds = nullptr;
};

// Fills OUT for SCENE under SPEC on CANVAS (the caller resolves the canvas:
// see resolve_canvas in render.h). Parts without a model are skipped. The
// hints change what is computed, never the result.
void prepare_view(const Scene& scene, const ViewSpec& spec, const Canvas& canvas,
                  PreparedView& out, const PrepareHints& hints = {});

// Moves a prepared view (object or shadow pass) to another canvas. Only the
// destination origin depends on the canvas (every position is prepared in
// the scratch window), so this equals preparing again for CANVAS.
void retarget_view(PreparedView& view, const Canvas& canvas);

}  // namespace cvrsplat::render
