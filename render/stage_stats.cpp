#include "render/stage_stats.h"

#include <time.h>

#include <atomic>
#include <cstdio>

namespace cvrsplat::render {
namespace {

std::atomic<bool> g_on{false};
std::atomic<uint64_t> g_ns[int(Stage::kCount)];
std::atomic<uint64_t> g_voxels{0}, g_drawn{0}, g_copied{0};
thread_local StageTimer* t_active = nullptr;

int64_t thread_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

const char* const kNames[] = {"decode", "prepare", "splat", "resolve", "layout", "png", "io"};
static_assert(sizeof(kNames) / sizeof(kNames[0]) == int(Stage::kCount));

}  // namespace

void enable_stage_stats(bool on) { g_on.store(on, std::memory_order_relaxed); }
bool stage_stats_enabled() { return g_on.load(std::memory_order_relaxed); }

StageTimer::StageTimer(Stage stage) : stage_(stage), on_(stage_stats_enabled()) {
  if (!on_) return;
  start_ = thread_ns();
  outer_ = t_active;
  if (outer_)  // pause the enclosing stage: its time so far is booked now
    g_ns[int(outer_->stage_)].fetch_add(uint64_t(start_ - outer_->start_), std::memory_order_relaxed);
  t_active = this;
}

StageTimer::~StageTimer() {
  if (!on_) return;
  const int64_t now = thread_ns();
  g_ns[int(stage_)].fetch_add(uint64_t(now - start_), std::memory_order_relaxed);
  t_active = outer_;
  if (outer_) outer_->start_ = now;  // resume it
}

void count_voxels(uint64_t n) {
  if (stage_stats_enabled()) g_voxels.fetch_add(n, std::memory_order_relaxed);
}

void count_views(uint64_t drawn, uint64_t copied) {
  if (!stage_stats_enabled()) return;
  g_drawn.fetch_add(drawn, std::memory_order_relaxed);
  g_copied.fetch_add(copied, std::memory_order_relaxed);
}

StageTotals stage_totals() {
  StageTotals t;
  for (int i = 0; i < int(Stage::kCount); ++i) t.seconds[i] = double(g_ns[i].load()) * 1e-9;
  t.voxels = g_voxels.load();
  t.views_drawn = g_drawn.load();
  t.views_copied = g_copied.load();
  return t;
}

std::string format_stage_stats(const StageTotals& t) {
  double sum = 0;
  for (double s : t.seconds) sum += s;
  std::string out = "stages (thread CPU seconds):";
  char buf[96];
  for (int i = 0; i < int(Stage::kCount); ++i) {
    std::snprintf(buf, sizeof buf, " %s %.3f (%.1f%%)", kNames[i], t.seconds[i],
                  sum > 0 ? 100 * t.seconds[i] / sum : 0.0);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "; voxels plotted %llu, views drawn %llu, copied %llu",
                static_cast<unsigned long long>(t.voxels), static_cast<unsigned long long>(t.views_drawn),
                static_cast<unsigned long long>(t.views_copied));
  return out + buf;
}

}  // namespace cvrsplat::render
