// BM_Splat/scalar and BM_Splat/simd: the same prepared views drawn by the
// scalar reference and the Highway kernel (render/splat.h), on real files and
// synthetic models, at zoom 0 and 16, one facing and all 8. Counters:
// voxels/s and views/s; bench/run reports the simd/scalar ratio per case.
// Preparation (float setup) is outside the timed loop; clearing the depth
// buffer, which every view needs, is inside.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "bench/synthetic.h"
#include "bench/util.h"
#include "core/cvr_read.h"
#include "render/render.h"
#include "render/splat.h"

namespace {

using namespace cvrsplat;

struct Case {
  std::shared_ptr<core::Model> model;
  std::vector<render::PreparedView> views;  // one per facing drawn
  uint64_t voxels_per_pass = 0;              // voxels the views plot in one pass
};

using Kernel = void (*)(const render::PreparedView&, const render::SplatTarget&, render::ClipCounts&);

Case make_case(std::shared_ptr<core::Model> model, int zoom, int facings) {
  Case c;
  c.model = std::move(model);
  const auto scene = render::Scene::of(*c.model);
  for (int k = 0; k < facings; ++k) {
    render::ViewSpec spec;
    spec.zoom = zoom;
    spec.facing = k;
    c.views.emplace_back();
    render::prepare_view(scene, spec, render::game_cell(zoom), c.views.back());
    for (const auto& ch : c.views.back().chains) c.voxels_per_pass += ch.count;
  }
  return c;
}

void run(benchmark::State& state, const Case& c, Kernel kernel) {
  const render::Canvas canvas = c.views.front().canvas;
  render::ImageU8 index(canvas.width, canvas.height);
  render::ImageU16 depth(canvas.width, canvas.height);
  render::SplatTarget t{index.row(0), index.stride(), depth.row(0), depth.stride(), nullptr, 0,
                        canvas.width, canvas.height};
  render::ClipCounts counts;
  for (auto _ : state) {
    for (const auto& v : c.views) {
      depth.fill(0xFFFF);
      kernel(v, t, counts);
    }
    benchmark::DoNotOptimize(index.row(0));
    benchmark::ClobberMemory();
  }
  state.counters["voxels/s"] =
      benchmark::Counter(double(c.voxels_per_pass), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["views/s"] =
      benchmark::Counter(double(c.views.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["voxels"] = double(c.voxels_per_pass / c.views.size());
}

void register_model(const std::string& label, std::shared_ptr<core::Model> model) {
  for (int zoom : {0, 16})
    for (int facings : {1, 8}) {
      auto c = std::make_shared<Case>(make_case(model, zoom, facings));
      const std::string tail = label + "/z" + std::to_string(zoom) + (facings == 1 ? "/f0" : "/f8");
      benchmark::RegisterBenchmark(("BM_Splat/scalar/" + tail).c_str(),
                                   [c](benchmark::State& s) { run(s, *c, render::splat_view_scalar); });
#if !CVRSPLAT_FORCE_SCALAR
      benchmark::RegisterBenchmark(("BM_Splat/simd/" + tail).c_str(),
                                   [c](benchmark::State& s) { run(s, *c, render::splat_view_simd); });
#endif
    }
}

int register_all() {
  for (const char* name : {"VI.cvr", "A.cvr", "VJT01.cvr", "VLIGHTS.cvr"}) {
    const std::string path = bench::real_file(name);
    if (path.empty()) continue;
    auto m = core::load_cvr(path);
    if (m) register_model(name, std::make_shared<core::Model>(std::move(m).value()));
  }
  for (uint32_t n : {10000u, 100000u, 1000000u, 4000000u}) {
    // upp 0.2: the serpentine box stays inside the cell at zoom 0 (1×1 splats).
    auto m = core::read_cvr(bench::serpentine_cvr(n, 0.2f));
    if (m) register_model("synthetic_" + std::to_string(n), std::make_shared<core::Model>(std::move(m).value()));
  }
  return 0;
}

const int registered = register_all();

}  // namespace
