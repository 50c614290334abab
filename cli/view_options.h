// The view options shared by `cvrsplat render` and `cvrsplat sheet`: one
// registration of the flags that fill render::ViewSpec (zoom, scale,
// scale-tweak, LOD, offset, animation file, light model and vector, level,
// splat, colour path), so both commands take them with the same names,
// checks and defaults (docs/render.md lists them). Facing, frame and canvas
// stay with each command: a sheet has many facings and frames.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "render/view.h"

namespace cvrsplat::cli {

struct ViewArgs {
  render::ViewSpec spec;
  std::string anim;  // --anim FILE, empty = each model's own animation
  std::vector<float> offset, light;
  std::string scale_tweak;
  float scale = 0;
};

void add_view_options(CLI::App& app, ViewArgs& a);

// Moves the parsed values into a.spec. On a usage error prints
// "CMD: what is wrong" to stderr and returns false (exit code 2).
bool finish_view_options(ViewArgs& a, const char* cmd);

}  // namespace cvrsplat::cli
