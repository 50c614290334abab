// The view options shared by `cvrsplat render` and `cvrsplat sheet`: one
// registration of the flags that fill render::ViewSpec (zoom, scale,
// scale-tweak, LOD, offset, animation file, light model, light and shadow
// light (render/light.h), level,
// splat, colour path), so both commands take them with the same names,
// checks and defaults (docs/render.md lists them). Facing, frame and canvas
// stay with each command: a sheet has many facings and frames.
//
// The batch options of the commands that write sheets on all cores (sheet,
// unit, units) are registered here once too: -j/--jobs, --progress,
// --no-progress, and the --shadow and --composite flags.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "sheet/batch.h"
#include "render/view.h"

namespace cvrsplat::cli {

struct ViewArgs {
  render::ViewSpec spec;
  std::string anim;  // --anim FILE, empty = each model's own animation
  std::vector<float> offset;
  std::string light, shadow_light;  // "shipped" | "builtin" | "x,y,z"; empty = not given
  std::string scale_tweak;
  float scale = 0;
};

void add_view_options(CLI::App& app, ViewArgs& a);

// True when --light was given (else a game folder's system.txt may set it).
inline bool light_given(const ViewArgs& a) { return !a.light.empty(); }

// Moves the parsed values into a.spec. On a usage error prints
// "CMD: what is wrong" to stderr and returns false (exit code 2).
bool finish_view_options(ViewArgs& a, const char* cmd);

struct BatchArgs {
  int jobs = 0;  // 0 = every core
  bool progress = false, no_progress = false;
  bool stats = false;  // --stats: where the time went (render/stage_stats.h), after the summary
};

// -j/--jobs, --progress ("one JSON line per finished WHAT on stdout"), --no-progress.
void add_batch_options(CLI::App& app, BatchArgs& a, const std::string& what);

// jobs and progress of sheet::BatchOptions; the rest left at their defaults.
// Turns the stage timers on with --stats. More jobs than cores are clamped
// to the cores, with a note on stderr
// ("CMD: -j N: using the C cores"): threads beyond them only cost memory.
sheet::BatchOptions batch_options(const BatchArgs& a, const char* cmd);

// --max-size N: the largest canvas or sheet side in pixels (render.h's
// kDefaultMaxSize, 16384); above it the job fails before allocating.
void add_max_size_option(CLI::App& app, int& max_size);

// With --stats, "CMD: stats: ..." lines on stderr: wall and process CPU
// seconds, views/s, voxels/s, MB/s written (the sizes of REPORT's files) and
// the stages' thread CPU seconds.
void print_stats(const BatchArgs& a, const sheet::BatchReport& report, const char* cmd);

// --shadow and --composite (the extra NAME_shadow / NAME_composite sheets).
void add_shadow_options(CLI::App& app, bool& shadow, bool& composite);

}  // namespace cvrsplat::cli
