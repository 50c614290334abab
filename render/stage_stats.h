// cvrsplat::render — where a job's time goes: per-stage thread-seconds and
// counts, for `--stats` (cli) and bench/jobs.
//
// Off by default, and then a StageTimer costs one relaxed load. When
// enabled, a StageTimer adds the thread's CPU time (CLOCK_THREAD_CPUTIME_ID:
// on a shared machine wall time would count the waits for a core) from its
// construction to its destruction to its stage, exclusively: a timer started inside another on
// the same thread (the file write inside a PNG encode) pauses the outer one,
// so the stages sum to the timed thread-time without double counting.
// Totals are process-wide, summed over threads (relaxed atomics).
#pragma once

#include <cstdint>
#include <string>

namespace cvrsplat::render {

enum class Stage { decode, prepare, splat, resolve, layout, png, io, kCount };

void enable_stage_stats(bool on);
bool stage_stats_enabled();

class StageTimer {
 public:
  explicit StageTimer(Stage stage);
  ~StageTimer();
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  Stage stage_;
  bool on_;
  int64_t start_ = 0;  // thread CPU time, ns
  StageTimer* outer_ = nullptr;
};

// FN() timed as STAGE.
template <class Fn>
auto timed(Stage stage, Fn&& fn) {
  const StageTimer t(stage);
  return fn();
}

// Counters (no-ops when disabled): voxels plotted, views drawn by the splat
// kernel and views that were copies of an identical one.
void count_voxels(uint64_t n);
void count_views(uint64_t drawn, uint64_t copied);

struct StageTotals {
  double seconds[int(Stage::kCount)] = {};
  uint64_t voxels = 0, views_drawn = 0, views_copied = 0;
};
StageTotals stage_totals();

// One line: each stage's thread-seconds and share, and the counters.
std::string format_stage_stats(const StageTotals& t);

}  // namespace cvrsplat::render
