// BM_Sheet: whole sheets rendered (views + layout, no PNG) with 1 and 2
// threads (PNG encoding: bench/bench_png.cpp); BM_VoxImport: the largest bundled .vox; BM_Encode: .cvr encoding.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "bench/util.h"
#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "import/vox_import.h"
#include "sheet/sheet.h"

namespace {

using namespace cvrsplat;

// A benchmark model over a sheet limit is a broken benchmark, not a result.
[[noreturn]] void die(const core::Error& e) {
  std::fprintf(stderr, "bench_sheet: %s\n", e.to_string().c_str());
  std::exit(1);
}

sheet::Sheet render_sheet(const render::Scene& scene, const sheet::SheetSpec& spec, int threads) {
  auto made = sheet::SheetBuilder::make(scene, spec);
  if (!made) die(made.error());
  sheet::SheetBuilder& builder = **made;
  std::atomic<int> next{0};
  auto work = [&] {
    for (int v; (v = next.fetch_add(1)) < builder.views();) (void)builder.render(v);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  auto sheet = builder.finish();
  if (!sheet) die(sheet.error());
  return std::move(sheet).value();
}

void register_sheet(const std::string& name) {
  const std::string path = bench::real_file(name);
  if (path.empty()) return;
  auto loaded = core::load_cvr(path);
  if (!loaded) return;
  auto model = std::make_shared<core::Model>(std::move(loaded).value());
  for (int threads : {1, 2}) {
    benchmark::RegisterBenchmark(("BM_Sheet/" + name + "/threads:" + std::to_string(threads)).c_str(),
                                 [model, threads](benchmark::State& state) {
                                   const auto scene = render::Scene::of(*model);
                                   sheet::SheetSpec spec;
                                   int views = 0;
                                   for (auto _ : state) {
                                     auto sheet = render_sheet(scene, spec, threads);
                                     views = int(sheet.cells.size());
                                     benchmark::DoNotOptimize(sheet.rgba.row(0));
                                   }
                                   state.counters["views"] = views;
                                   state.counters["views/s"] = benchmark::Counter(
                                       views, benchmark::Counter::kIsIterationInvariantRate);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

std::string largest_vox() {
  const char* e = std::getenv("CVRSPLAT_VOXELS");
  const std::filesystem::path dir = (e && *e) ? e : CVRSPLAT_DEFAULT_VOXELS;
  std::string best;
  uintmax_t size = 0;
  std::error_code ec;
  for (const auto& f : std::filesystem::recursive_directory_iterator(dir, ec))
    if (f.path().extension() == ".vox" && f.file_size() > size) {
      size = f.file_size();
      best = f.path().string();
    }
  return best;
}

void BM_VoxImport(benchmark::State& state) {
  const std::string path = largest_vox();
  if (path.empty()) return state.SkipWithError("no .vox models (set CVRSPLAT_VOXELS)");
  auto bytes = core::read_file_bytes(path);
  if (!bytes) return state.SkipWithError(bytes.error().to_string().c_str());
  size_t voxels = 0;
  for (auto _ : state) {
    auto scene = import::parse_vox(*bytes, path);
    if (!scene) return state.SkipWithError(scene.error().to_string().c_str());
    voxels = 0;
    for (const auto& m : scene->models) voxels += m.voxels.size();
    auto model = import::model_from_vox(*scene, import::VoxImportOptions{});
    if (!model) return state.SkipWithError(model.error().to_string().c_str());
    benchmark::DoNotOptimize(model);
  }
  state.SetLabel(std::filesystem::path(path).filename().string());
  state.counters["voxels/s"] = benchmark::Counter(double(voxels), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_VoxImport)->Unit(benchmark::kMillisecond);

void BM_Encode(benchmark::State& state, const char* name) {
  const std::string path = bench::real_file(name);
  if (path.empty()) return state.SkipWithError("no real game files (set CVRSPLAT_SMAC)");
  auto m = core::load_cvr(path);
  if (!m) return state.SkipWithError(m.error().to_string().c_str());
  size_t voxels = 0;
  for (const auto& o : m->objects)
    for (const auto& l : o.lods) voxels += l.voxels.size();
  for (auto _ : state) {
    auto bytes = core::write_cvr(*m);
    if (!bytes) return state.SkipWithError(bytes.error().to_string().c_str());
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["voxels/s"] = benchmark::Counter(double(voxels), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_Encode, VI, "VI.cvr")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Encode, VJT01, "VJT01.cvr")->Unit(benchmark::kMillisecond);

const int registered = (register_sheet("VI.cvr"), register_sheet("Ni.cvr"), 0);

}  // namespace
