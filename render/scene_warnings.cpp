#include "render/scene_warnings.h"

#include <algorithm>
#include <cmath>

#include "render/prepare.h"

namespace cvrsplat::render {
namespace {

template <class Array>
bool finite(const Array& a) {
  for (float v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

std::vector<std::string> scene_warnings(const Scene& scene) {
  std::vector<std::string> out;
  for (size_t pi = 0; pi < scene.parts.size(); ++pi) {
    const ScenePart& part = scene.parts[pi];
    if (!part.model) continue;
    const std::string who = scene.parts.size() > 1 ? "part " + std::to_string(pi) + ": " : "";
    bool has_voxels = false;
    for (const core::Object& o : part.model->objects) has_voxels |= !o.lods.empty();
    // Only the palette that is used: the scene's own, or its first part's
    // (a colour table replaces the shade table, so its model's palette is not used either).
    const bool palette_used = !scene.palette && pi == 0 && !part.colour_table;
    if (has_voxels && palette_used && !part.model->has_palette)
      out.push_back(who + "the file has no PALETTE_DATA: every voxel is drawn black");
    for (size_t oi = 0; oi < part.model->objects.size(); ++oi) {
      const core::Animation* anim = part_animation(part, oi);
      if (part.model->objects[oi].lods.empty() || !anim) continue;
      const core::Animation& a = *anim;
      size_t bad = 0, first = 0;
      for (size_t f = 0; f < std::max(a.location.size(), a.matrix.size()); ++f) {
        const bool ok = (f >= a.location.size() || finite(a.location[f])) && (f >= a.matrix.size() || finite(a.matrix[f]));
        if (!ok && bad++ == 0) first = f;
      }
      if (bad > 0)
        out.push_back(who + "object " + std::to_string(oi) + " (" + part.model->objects[oi].name + ") has a " +
                      "non-finite location or matrix in " + std::to_string(bad) + " frame(s), first frame " +
                      std::to_string(first) + ": it is not drawn there");
    }
  }
  return out;
}

}  // namespace cvrsplat::render
