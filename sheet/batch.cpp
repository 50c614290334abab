#include "sheet/batch.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <system_error>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/text.h"
#include "io/json_text.h"

namespace cvrsplat::sheet {

int batch_threads(int jobs) {
  if (jobs > 0) return jobs;
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {

using Clock = std::chrono::steady_clock;


struct Task {
  enum Kind { open, run, close } kind;
  size_t job;
  int index = 0;
};

struct JobState {
  int steps = 0, done = 0;
  bool failed = false, finished = false;
  Clock::time_point start;
};

class Runner {
 public:
  Runner(std::vector<std::unique_ptr<BatchJob>>& jobs, const BatchOptions& o)
      : jobs_(jobs), opt_(o), state_(jobs.size()), start_(Clock::now()) {
    report_.written.resize(jobs.size());
    mode_ = o.progress;
    if (mode_ == Progress::automatic)
      mode_ = (o.progress_out && isatty(fileno(o.progress_out))) ? Progress::bar : Progress::none;
  }

  BatchReport run() {
    const int n = batch_threads(opt_.jobs);
    std::vector<std::thread> workers;
    // A thread the system refuses (`-j 100000`) is not an abort: the batch
    // runs on the workers it got (at least this one).
    try {
      for (int i = 1; i < n; ++i) workers.emplace_back([this] { work(); });
    } catch (const std::system_error&) {
    }
    work();
    for (auto& t : workers) t.join();
    report_.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    if (mode_ == Progress::bar) {
      draw_bar(true);
      std::fputc('\n', opt_.progress_out);
    }
    std::sort(report_.failures.begin(), report_.failures.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    BatchReport out = std::move(report_.base);
    for (auto& f : report_.failures) out.failures.push_back(std::move(f.second));
    out.written = std::move(report_.written);
    out.seconds = report_.seconds;
    out.interrupted = interrupted_;
    if (interrupted_ && opt_.errors_out)
      std::fprintf(opt_.errors_out, "%s: interrupted: %zu file(s) not done\n", opt_.what.c_str(),
                   jobs_.size() - size_t(out.ok + out.failed));
    if (!opt_.quiet && opt_.errors_out)
      std::fprintf(opt_.errors_out, "%s: %d file%s ok, %d failed, %lld views, %.2f s\n",
                   opt_.what.c_str(), out.ok, out.ok == 1 ? "" : "s", out.failed, out.views,
                   out.seconds);
    return out;
  }

 private:
  // Picks the next task: queued work of open jobs first, then a new job.
  bool next(std::unique_lock<std::mutex>& lock, Task& t) {
    for (;;) {
      if (opt_.cancel && opt_.cancel->load()) {
        interrupted_ = true;
        return false;
      }
      if (!ready_.empty()) {
        t = ready_.front();
        ready_.pop_front();
        return true;
      }
      if (next_job_ < jobs_.size()) {
        t = Task{Task::open, next_job_++};
        return true;
      }
      if (running_ == 0) return false;
      cv_.wait(lock);
    }
  }

  void work() {
    std::unique_lock<std::mutex> lock(mu_);
    Task t{};
    while (next(lock, t)) {
      JobState& js = state_[t.job];
      if (js.failed) continue;  // its remaining steps are skipped
      ++running_;
      lock.unlock();
      std::string error, kind;
      const char* stage = t.kind == Task::open ? "input" : t.kind == Task::run ? "render" : "output";
      const auto failed = [&](const core::Error& e) {
        error = e.to_string(), kind = core::kind_name(e.kind);
      };
      core::Result<int> opened = 0;
      core::Result<std::vector<std::string>> closed = std::vector<std::string>{};
      try {
        if (t.kind == Task::open) {
          opened = jobs_[t.job]->open();
          if (!opened) failed(opened.error());
        } else if (t.kind == Task::run) {
          if (auto st = jobs_[t.job]->step(t.index); !st) failed(st.error());
        } else {
          closed = jobs_[t.job]->close();
          if (!closed) failed(closed.error());
        }
      } catch (const std::exception& e) {
        error = std::string("internal error: ") + e.what(), kind = "internal";
      } catch (...) {
        error = "internal error", kind = "internal";
      }
      lock.lock();
      --running_;
      if (!error.empty()) {
        fail(t.job, error, kind, stage);
      } else if (t.kind == Task::open) {
        js.start = Clock::now();
        js.steps = *opened;
        if (js.steps == 0) ready_.push_front(Task{Task::close, t.job});
        for (int i = 0; i < js.steps; ++i) ready_.push_back(Task{Task::run, t.job, i});
      } else if (t.kind == Task::run) {
        ++views_done_;
        if (++js.done == js.steps) ready_.push_front(Task{Task::close, t.job});
      } else {
        finish(t.job, std::move(*closed));
      }
      progress();
      cv_.notify_all();
    }
    cv_.notify_all();
  }

  void warn(size_t job) {
    if (!opt_.errors_out || !opt_.warnings) return;
    const std::vector<std::string> warnings = jobs_[job]->warnings();
    if (!warnings.empty()) clear_bar();
    for (const std::string& w : warnings)
      std::fprintf(opt_.errors_out, "cvrsplat: %s: warning: %s\n", core::printable(jobs_[job]->label()).c_str(),
                   core::printable(w).c_str());
  }

  void fail(size_t job, const std::string& message, const std::string& kind, const std::string& stage) {
    JobState& js = state_[job];
    js.failed = js.finished = true;
    ++report_.base.failed;
    clear_bar();
    warn(job);
    // Errors that already name the input are not prefixed with it twice.
    // Both come from outside (file names, exception texts): shown printable
    // (core/text.h), as Error::to_string already is.
    const std::string label = core::printable(jobs_[job]->label());
    const std::string shown = core::printable(message);
    const bool named = shown.rfind(label + ":", 0) == 0;
    if (opt_.errors_out)
      std::fprintf(opt_.errors_out, "cvrsplat: %s%s%s\n", named ? "" : label.c_str(),
                   named ? "" : ": ", shown.c_str());
    report_.failures.push_back({job, BatchFailure{jobs_[job]->label(), shown, kind, stage}});
    if (mode_ == Progress::lines && opt_.lines_out) {
      nlohmann::ordered_json line{
          {"file", jobs_[job]->label()}, {"ok", false}, {"error", shown}, {"kind", kind}, {"stage", stage}};
      std::fprintf(opt_.lines_out, "%s\n", io::json_text(line).c_str());
      std::fflush(opt_.lines_out);
    }
  }

  void finish(size_t job, std::vector<std::string> written) {
    JobState& js = state_[job];
    js.finished = true;
    ++report_.base.ok;
    report_.base.views += js.steps;
    warn(job);
    if (mode_ == Progress::lines && opt_.lines_out) {
      const double s = std::chrono::duration<double>(Clock::now() - js.start).count();
      nlohmann::ordered_json line{{"file", jobs_[job]->label()}, {"ok", true}, {"views", js.steps},
                                  {"seconds", double(int64_t(s * 1000 + 0.5)) / 1000},
                                  {"outputs", written}};
      std::fprintf(opt_.lines_out, "%s\n", io::json_text(line).c_str());
      std::fflush(opt_.lines_out);
    }
    report_.written[job] = std::move(written);
  }

  void clear_bar() {
    if (mode_ == Progress::bar && bar_drawn_) std::fputs("\r\033[K", opt_.progress_out);
    bar_drawn_ = false;
  }

  void progress() {
    if (mode_ != Progress::bar) return;
    const auto now = Clock::now();
    if (bar_drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    draw_bar(false);
  }

  void draw_bar(bool final) {
    const int files = int(jobs_.size());
    const int done = report_.base.ok + report_.base.failed;
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    const int width = 24;
    const int fill = files ? done * width / files : width;
    char bar[width + 1];
    for (int i = 0; i < width; ++i) bar[i] = i < fill ? '#' : '.';
    bar[width] = 0;
    char eta[32] = "";
    if (!final && done > 0 && done < files) {
      const int s = int(t / done * (files - done) + 0.5);
      std::snprintf(eta, sizeof eta, "  ETA %d:%02d", s / 60, s % 60);
    }
    std::fprintf(opt_.progress_out, "\r\033[K[%s] %d/%d files  %lld views  %.1f views/s%s", bar,
                 done, files, views_done_, t > 0 ? double(views_done_) / t : 0.0, eta);
    std::fflush(opt_.progress_out);
    bar_drawn_ = true;
  }

  std::vector<std::unique_ptr<BatchJob>>& jobs_;
  const BatchOptions& opt_;
  Progress mode_;
  std::vector<JobState> state_;
  Clock::time_point start_, last_draw_{};
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Task> ready_;
  size_t next_job_ = 0;
  int running_ = 0;
  long long views_done_ = 0;
  bool bar_drawn_ = false, interrupted_ = false;
  struct {
    BatchReport base;
    std::vector<std::pair<size_t, BatchFailure>> failures;
    std::vector<std::vector<std::string>> written;
    double seconds = 0;
  } report_;
};

}  // namespace

BatchReport run_batch(std::vector<std::unique_ptr<BatchJob>>& jobs, const BatchOptions& options) {
  return Runner(jobs, options).run();
}

}  // namespace cvrsplat::sheet
