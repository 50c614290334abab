// BM_Decode: real files (skipped when absent) and synthetic serpentine models
// of 1k..4M voxels. Counters: voxels/s and bytes/s. Each iteration decodes
// bytes in memory into a Model and destroys it. The bytes are shared with
// the Model (core::SharedBytes), as load_cvr hands over a file it read: its
// palette and shade tables then view them instead of copying 6.9 KB.
// real_all_span decodes from spans, the tables copied, for comparison.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>

#include "bench/synthetic.h"
#include "bench/util.h"
#include "core/cvr_read.h"

namespace {

using namespace cvrsplat;

void decode_bytes(benchmark::State& state, const core::SharedBytes& shared) {
  const std::vector<uint8_t>& bytes = *shared;
  size_t voxels = 0;
  for (auto _ : state) {
    auto m = core::read_cvr(shared);
    if (!m) {
      state.SkipWithError(m.error().to_string().c_str());
      return;
    }
    voxels = 0;
    for (const auto& o : m->objects)
      for (const auto& b : o.lods) voxels += b.voxels.size();
    benchmark::DoNotOptimize(m);
  }
  state.counters["voxels/s"] = benchmark::Counter(double(voxels), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes/s"] = benchmark::Counter(double(bytes.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["voxels"] = double(voxels);
}

void BM_DecodeSynthetic(benchmark::State& state) {
  static std::map<int64_t, core::SharedBytes> cache;
  auto& bytes = cache[state.range(0)];
  if (!bytes) bytes = std::make_shared<const std::vector<uint8_t>>(bench::serpentine_cvr(uint32_t(state.range(0))));
  decode_bytes(state, bytes);
}
BENCHMARK(BM_DecodeSynthetic)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Arg(4000000)
    ->Name("BM_Decode/synthetic");

// Every real file in turn; shared bytes, or spans when `span` (the tables copied).
void decode_real_all(benchmark::State& state, bool span) {
  const auto files = bench::real_files();
  if (files.empty()) {
    state.SkipWithError("no real game files (set CVRSPLAT_SMAC)");
    return;
  }
  std::vector<core::SharedBytes> all;
  size_t bytes = 0;
  for (const auto& f : files) {
    auto b = core::read_file_bytes(f);
    if (b) { bytes += b->size(); all.push_back(std::make_shared<const std::vector<uint8_t>>(std::move(b).value())); }
  }
  size_t voxels = 0;
  for (auto _ : state) {
    voxels = 0;
    for (const auto& b : all) {
      auto m = span ? core::read_cvr(std::span<const uint8_t>(*b)) : core::read_cvr(b);
      for (const auto& o : m->objects)
        for (const auto& l : o.lods) voxels += l.voxels.size();
      benchmark::DoNotOptimize(m);
    }
  }
  state.counters["voxels/s"] = benchmark::Counter(double(voxels), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes/s"] = benchmark::Counter(double(bytes), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["files"] = double(all.size());
}
void BM_DecodeRealAll(benchmark::State& state) { decode_real_all(state, false); }
void BM_DecodeRealAllSpan(benchmark::State& state) { decode_real_all(state, true); }
BENCHMARK(BM_DecodeRealAll)->Name("BM_Decode/real_all")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeRealAllSpan)->Name("BM_Decode/real_all_span")->Unit(benchmark::kMillisecond);

void register_real_files() {
  for (const auto& f : bench::real_files()) {
    const std::string name = std::filesystem::path(f).filename().string();
    benchmark::RegisterBenchmark(("BM_Decode/real/" + name).c_str(), [f](benchmark::State& st) {
      static thread_local std::map<std::string, core::SharedBytes> cache;
      auto& bytes = cache[f];
      if (!bytes) {
        auto b = core::read_file_bytes(f);
        if (!b) { st.SkipWithError(b.error().to_string().c_str()); return; }
        bytes = std::make_shared<const std::vector<uint8_t>>(std::move(b).value());
      }
      decode_bytes(st, bytes);
    });
  }
}

const int registered = (register_real_files(), 0);

}  // namespace
