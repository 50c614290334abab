#include "render/prepare_cache.h"

#include <cstring>
#include <mutex>

namespace cvrsplat::render {
namespace {

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

}  // namespace

PrepareCache::Key PrepareCache::key(const ScenePart& part, const ViewSpec& spec, float scale) {
  Key k{};
  size_t n = 0;
  for (const core::Model* m : {part.model, part.anim}) {
    const auto address = uint64_t(reinterpret_cast<uintptr_t>(m));
    k[n++] = uint32_t(address);
    k[n++] = uint32_t(address >> 32);
  }
  k[n++] = uint32_t(part.frame >= 0 ? part.frame : spec.frame);  // object_pose's frame, before the wrap
  for (float v : part.offset) k[n++] = bits(v);
  for (float v : spec.offset) k[n++] = bits(v);
  k[n++] = uint32_t(spec.facing);
  k[n++] = bits(scale);
  k[n++] = uint32_t(spec.lod);
  for (float v : spec.light) k[n++] = bits(v);
  k[n++] = uint32_t(spec.light_model);
  k[n++] = uint32_t(spec.splat);  // the objects' bounds depend on the footprint
  return k;
}

size_t PrepareCache::Hash::operator()(const Key& k) const {
  uint64_t h = 0;
  for (uint32_t w : k) h = (h ^ w) * 0x9E3779B97F4A7C15ull + (h >> 31);  // every bit reaches the top
  return size_t(h ^ (h >> 32));
}

const PrepareCache::Entry* PrepareCache::find(const Key& key) const {
  const std::shared_lock lock(mu_);
  const auto it = entries_.find(key);
  // unordered_map nodes do not move on rehash: the entry stays where it is.
  return it == entries_.end() ? nullptr : &it->second;
}

const PrepareCache::Entry* PrepareCache::insert(const Key& key, const Entry& entry) {
  const size_t size = sizeof(Key) + sizeof(Entry) + 64 + entry.objects.size() * sizeof(PreparedObject) +
                      entry.chains.size() * sizeof(ChainStart) +
                      entry.bounds.size() * sizeof(std::optional<PixelBox>);  // 64: the node's links and heap headers
  const std::unique_lock lock(mu_);
  if (const auto it = entries_.find(key); it != entries_.end()) return &it->second;
  if (bytes_ + size > max_bytes_) return nullptr;
  bytes_ += size;
  return &entries_.emplace(key, entry).first->second;
}

const uint8_t* PrepareCache::colour_table(const uint8_t* src) {
  {
    const std::shared_lock lock(mu_);
    if (const auto it = tables_.find(src); it != tables_.end()) return it->second.data();
  }
  const size_t n = size_t(core::kLevels) * core::kColours;
  const std::unique_lock lock(mu_);
  if (const auto it = tables_.find(src); it != tables_.end()) return it->second.data();
  if (bytes_ + n + kColourTablePad + 64 > max_bytes_) return nullptr;
  bytes_ += n + kColourTablePad + 64;
  std::vector<uint8_t> t(src, src + n);
  t.resize(n + kColourTablePad, 0);
  return tables_.emplace(src, std::move(t)).first->second.data();
}

LodBoxes::Box PrepareCache::lod_box(const core::LodBlock& lod) {
  {
    const std::shared_lock lock(mu_);
    if (const auto it = lod_boxes_.find(&lod); it != lod_boxes_.end()) return it->second;
  }
  const LodBoxes::Box box = LodBoxes::of(lod);  // outside the lock: a scan of the LOD's voxels
  constexpr size_t kSize = sizeof(const core::LodBlock*) + sizeof(LodBoxes::Box) + 32;  // + node and links
  const std::unique_lock lock(mu_);
  if (bytes_ + kSize <= max_bytes_ && lod_boxes_.emplace(&lod, box).second) bytes_ += kSize;
  return box;
}

size_t PrepareCache::bytes() const {
  const std::shared_lock lock(mu_);
  return bytes_;
}

}  // namespace cvrsplat::render
