// The `diff` report and verdict, shared by `cvrsplat diff` (PNG files,
// libpng) and the `cvrsplat-diff` executable (any format OpenImageIO reads),
// which `cvrsplat diff` runs in its place when an input is not a PNG, so
// that the CLI itself never loads OpenImageIO.
// Exit codes: 0 PASS, 1 FAILURE (including different sizes), 2 error (a
// file missing or unreadable, or -o naming an input).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>

#include "core/result.h"
#include "render/image.h"

namespace cvrsplat::cli {

struct DiffArgs {
  std::string a, b, out;
  int threshold = 0;
  uint64_t fail_count = 0;
  double fail_percent = 0;
};

// Registers the positional files and the options on APP.
void add_diff_options(CLI::App& app, DiffArgs& args);

// The same options as an argument list (for running cvrsplat-diff).
std::vector<std::string> diff_argv(const DiffArgs& args);

using ImageReader = std::function<core::Result<render::ImageRgba8>(const std::string&)>;

// Reads both images with READ, prints the report, writes -o; returns the exit code.
// PROGRAM prefixes error messages.
int run_diff(const DiffArgs& args, const ImageReader& read, const char* program);

}  // namespace cvrsplat::cli
