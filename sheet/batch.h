// cvrsplat::sheet — running many outputs on all cores.
//
// A BatchJob is one output (a sheet): open() reads its inputs and says how
// many independent steps (views) it has, step(i) runs them — concurrently,
// on any worker, for distinct i — and close() assembles and writes, returning
// the files written. run_batch spreads the steps of all jobs over `jobs`
// threads; workers prefer the steps and closes of jobs already open, so only
// about `jobs` jobs are in memory at a time. A job that fails (an Error or an
// exception from any stage) is reported with its label and reason and its
// remaining work is skipped; every other job still completes. Jobs never
// share mutable state through the runner, so what they write cannot depend
// on the number of threads.
//
// Progress goes to BatchOptions::progress_out: a bar (files and views done,
// rate, ETA) redrawn on one line when it is a terminal and progress is auto;
// with Progress::lines one JSON line per finished job (machine-readable);
// nothing with Progress::none. Failures always go to errors_out; the summary
// line too unless quiet, the jobs' warnings unless warnings is false.
// exit_code(): 0, 1 if any job failed, 130 if interrupted.
#pragma once

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/result.h"

namespace cvrsplat::sheet {

class BatchJob {
 public:
  virtual ~BatchJob() = default;
  virtual std::string label() const = 0;  // the input, as the user named it
  virtual core::Result<int> open() = 0;   // → number of steps (0 allowed)
  virtual core::Status step(int i) = 0;
  virtual core::Result<std::vector<std::string>> close() = 0;
  // Problems that did not stop the job (e.g. a model without a palette),
  // printed to errors_out as "LABEL: warning: ..." once the job has finished.
  virtual std::vector<std::string> warnings() const { return {}; }
};

enum class Progress { automatic, bar, lines, none };

struct BatchOptions {
  int jobs = 0;  // worker threads; 0 = every core
  Progress progress = Progress::automatic;
  std::FILE* progress_out = stderr;  // bar (lines go to stdout unless set)
  std::FILE* lines_out = stdout;
  std::FILE* errors_out = stderr;
  bool quiet = false;  // no summary line
  bool warnings = true;  // print the jobs' warnings (false: --quiet)
  std::string what = "sheet";  // summary prefix
  // When it becomes true (e.g. from a SIGINT handler) no new work starts; the
  // tasks running finish, so every file written is whole, and run_batch
  // returns with `interrupted` set. Jobs not finished are neither ok nor failed.
  const std::atomic<bool>* cancel = nullptr;
};

// For scripts: KIND says what went wrong, the core::ErrorKind's name of the
// job's Error ("format", "io", "limit", "not_found", "usage"; core/result.h),
// or "internal" for an exception. STAGE says where: "input" (reading,
// decoding or refusing its inputs: open()), "render" (a view: step()),
// "output" (laying out or writing the files: close()).
struct BatchFailure {
  std::string label, message, kind, stage;
};

struct BatchReport {
  int ok = 0, failed = 0;
  long long views = 0;  // steps completed by jobs that succeeded
  double seconds = 0;
  std::vector<BatchFailure> failures;  // in job order
  std::vector<std::vector<std::string>> written;  // per job, in job order
  bool interrupted = false;
  int exit_code() const { return interrupted ? 130 : failed ? 1 : 0; }
};

BatchReport run_batch(std::vector<std::unique_ptr<BatchJob>>& jobs, const BatchOptions& options);

// The worker count `jobs` = 0 means (at least 1).
int batch_threads(int jobs);

}  // namespace cvrsplat::sheet
