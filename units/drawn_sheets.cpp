#include "units/drawn_sheets.h"

#include <algorithm>
#include <cstring>

namespace cvrsplat::units {

namespace {

uint64_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);  // −0 ≠ 0: equal keys only for equal later arithmetic
  return u;
}

uint64_t address(const void* p) { return uint64_t(reinterpret_cast<uintptr_t>(p)); }

size_t encoded_bytes(const sheet::EncodedSheet& e) {
  size_t n = 0;
  for (const auto& png : e.pngs) n += png.size();
  return n;
}

}  // namespace

DrawnSheets::Key DrawnSheets::key(const render::Scene& scene, const sheet::SheetSpec& spec) {
  Key k = {address(scene.palette),
           uint64_t(int64_t(spec.view.scale_num)),
           uint64_t(int64_t(spec.view.scale_den)),
           uint64_t(int64_t(spec.first_frame)),
           uint64_t(int64_t(spec.last_frame))};
  for (const render::ScenePart& p : scene.parts)
    k.insert(k.end(), {address(p.model), address(p.anim), bits(p.offset[0]), bits(p.offset[1]), bits(p.offset[2]),
                       uint64_t(int64_t(p.frame)), address(p.colour_table)});
  return k;
}

std::shared_ptr<const DrawnSheets::Drawn> DrawnSheets::find(const Key& key) const {
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [k, d] : kept_)
    if (k == key) return d;
  return nullptr;
}

std::shared_ptr<const DrawnSheets::Drawn> DrawnSheets::keep(const Key& key, const sheet::Sheet& sheet,
                                                             sheet::EncodedSheet encoded) {
  auto d = std::make_shared<Drawn>();
  d->layout.cell = sheet.cell;
  d->layout.width = sheet.width;
  d->layout.height = sheet.height;
  d->layout.facings = sheet.facings;
  d->layout.frames = sheet.frames;
  d->layout.cells = sheet.cells;
  d->layout.palette = sheet.palette;
  d->encoded = std::move(encoded);
  const size_t bytes = encoded_bytes(d->encoded);
  if (bytes > kMaxBytes) return d;
  std::lock_guard<std::mutex> lock(mu_);
  if (std::any_of(kept_.begin(), kept_.end(), [&](const auto& e) { return e.first == key; })) return d;
  while (!kept_.empty() && (kept_.size() >= kKeep || bytes_ + bytes > kMaxBytes)) {
    bytes_ -= encoded_bytes(kept_.front().second->encoded);
    kept_.pop_front();
  }
  kept_.emplace_back(key, d);
  bytes_ += bytes;
  return d;
}

}  // namespace cvrsplat::units
