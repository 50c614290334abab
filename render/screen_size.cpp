#include "render/screen_size.h"

#include <cmath>
#include <string>

#include "core/cvr_write.h"

namespace cvrsplat::render {
namespace {

void scale_upp(core::Model& m, double k, const std::vector<std::vector<float>>& base) {
  for (size_t o = 0; o < m.objects.size(); ++o)
    for (size_t l = 0; l < m.objects[o].lods.size(); ++l)
      m.objects[o].lods[l].units_per_voxel = float(base[o][l] * k);
}

bool fits(const ScreenSize& s, const ScreenSize& t) { return s.width <= t.width && s.height <= t.height; }

}  // namespace

ScreenSize screen_size(const core::Model& model) {
  const Scene scene = Scene::of(model);
  PreparedView scratch;
  const int facings[8] = {0, 1, 2, 3, 4, 5, 6, 7}, frames[1] = {0};
  const PixelBox b = scene_extent(scene, ViewSpec{}, facings, frames, scratch);
  if (b.empty()) return {};
  return {b.x1 - b.x0 + 1, b.y1 - b.y0 + 1};
}

core::Result<ScreenSize> fit_scale(core::Model& model, ScreenSize target) {
  // Measured on a copy whose unchained blocks (fresh from the importer) get
  // the chains the writer would give them: the renderer draws walks.
  core::Model work = model;
  std::vector<std::vector<float>> base;
  for (auto& o : work.objects) {
    base.emplace_back();
    for (auto& l : o.lods) {
      base.back().push_back(l.units_per_voxel);
      if (!l.chains.empty()) continue;
      CVRSPLAT_TRY(chained, core::chain_block(l, work.version > 10.05f));
      l = std::move(chained);
    }
  }
  const ScreenSize now = screen_size(work);
  if (now.width <= 0) return core::make_error(core::ErrorKind::usage, "the model draws nothing at zoom 0");
  // Bisection on log k: lo fits, hi does not. The size grows with k (up to a
  // pixel of rounding), so this finds the largest fitting scale to 2^-24.
  double lo = std::log2(std::min(double(target.width) / now.width, double(target.height) / now.height));
  double hi = lo;
  auto size_at = [&](double e) { scale_upp(work, std::exp2(e), base); return screen_size(work); };
  for (int i = 0; !fits(size_at(lo), target); ++i) {
    if (i > 20)
      return core::make_error(core::ErrorKind::usage, "no scale makes the model fit the target size");
    lo -= 1;
  }
  for (int i = 0; fits(size_at(hi), target); ++i) {
    if (i > 20)
      return core::make_error(core::ErrorKind::usage,
                              "the model stays smaller than the target at every scale");
    hi += 1;
  }
  while (hi - lo > 0x1p-24) {
    const double mid = (lo + hi) / 2;
    (fits(size_at(mid), target) ? lo : hi) = mid;
  }
  const ScreenSize got = size_at(lo);
  scale_upp(model, std::exp2(lo), base);
  return got;
}

}  // namespace cvrsplat::render
