// cvrsplat::render — prepared objects kept across views and sheets.
//
// What prepare_view computes for an object (its LOD, projection and 24.8
// steps, light row, cover half-sizes and the rounded start of every chain,
// prepare.h) follows from its pose and the spec's facing, scale, forced LOD
// and light, and the poses of a part's objects follow from the part's models,
// frame and offset and the spec's offset (object_pose): not from the canvas,
// the part's colour table or the other parts. A PrepareCache keeps every
// object of a part prepared under exactly those inputs, bit for bit, so a
// view whose part was already prepared so copies it: the chassis of every
// design of a unit catalogue, whose designs differ in other parts and colour
// tables but share the chassis' frames, facings and scale (the colour
// tables, copied with padding per view before, are kept once too). One entry per
// part and view keeps lookups few and the copies contiguous (an entry per
// object cost as much to find as to compute).
//
// An entry made with the view's LodBoxes (PrepareHints::boxes) also keeps
// each object's extent bound (extent_bound.h), which follows from the same
// inputs, the splat mode (in the key) and the LOD's voxel box.
//
// Thread-safe (lookups share a lock; an entry is never changed or removed
// once inserted, so a found entry is read without the lock). At most
// max_bytes of entries are kept; past that, prepare_view computes as it
// does without a cache. It also keeps the voxel box of each LOD a sheet's
// LodBoxes asked for (extent_bound.h), so each is scanned once per run.
// Keys hold model addresses: every model prepared
// through a cache must outlive it (units::ModelCache owns one beside its
// models, which live for the whole run).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <shared_mutex>
#include <unordered_map>
#include <vector>

#include "render/extent_bound.h"
#include "render/prepare.h"
#include "render/render.h"

namespace cvrsplat::render {

class PrepareCache {
 public:
  // Every input of a part's preparation, as raw bits (−0 ≠ 0, NaN = NaN):
  // equal keys give equal prepared objects.
  using Key = std::array<uint32_t, 19>;
  static Key key(const ScenePart& part, const ViewSpec& spec, float scale);

  // Every object of the part in file order; lod == nullptr for one the view
  // does not draw (hidden at the frame, no geometry, a pose off the screen).
  // Chains are indexed from 0 in CHAINS; slot, part and the colour tables are
  // the view's to set. BOUNDS: one per object (object_extent_bound), or
  // none when the entry was made without LodBoxes.
  struct Entry {
    std::vector<PreparedObject> objects;
    std::vector<ChainStart> chains;
    std::vector<std::optional<PixelBox>> bounds;
  };

  explicit PrepareCache(size_t max_bytes = size_t(256) << 20) : max_bytes_(max_bytes) {}
  PrepareCache(const PrepareCache&) = delete;
  PrepareCache& operator=(const PrepareCache&) = delete;

  // The entry for KEY, or nullptr; valid for the cache's lifetime.
  const Entry* find(const Key& key) const;
  // Keeps a copy of ENTRY under KEY and returns it (the one kept first when
  // the key is present), or nullptr when the cache is full.
  const Entry* insert(const Key& key, const Entry& entry);

  // A part's 6144-byte colour table (SRC) with the kernels' padding (prepare.h),
  // copied once: views point at it instead of copying it. nullptr when full.
  const uint8_t* colour_table(const uint8_t* src);

  // LodBoxes::of(LOD), computed once (kept while the cache has room).
  LodBoxes::Box lod_box(const core::LodBlock& lod);

  size_t bytes() const;

 private:
  struct Hash {
    size_t operator()(const Key& k) const;
  };
  mutable std::shared_mutex mu_;
  std::unordered_map<Key, Entry, Hash> entries_;
  std::unordered_map<const uint8_t*, std::vector<uint8_t>> tables_;
  std::unordered_map<const core::LodBlock*, LodBoxes::Box> lod_boxes_;
  size_t bytes_ = 0, max_bytes_;
};

}  // namespace cvrsplat::render
