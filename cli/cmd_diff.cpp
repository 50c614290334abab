// `cvrsplat diff A B [--fail N] [--fail-count N] [--fail-percent P] [-o diff.png]`:
// compares two images as RGBA (io/image_diff.h) and prints a report
// shaped like OpenImageIO's idiff (cli/diff_run.h). Two PNGs are read here
// through libpng. When either file exists and is not a PNG, the command
// runs `cvrsplat-diff` (built beside cvrsplat, linked with OpenImageIO, so
// EXR, TIFF and the rest work) with the same arguments: OpenImageIO and its
// ~230 shared libraries are loaded only on that path.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/diff_run.h"
#include "core/file_read.h"
#include "io/png_codec.h"
#include "io/png_io.h"

namespace cvrsplat::cli {
namespace {

// Replaces this process with cvrsplat-diff: the sibling of this executable,
// else the first one on PATH. Returns only on failure.
int exec_full_diff(const DiffArgs& args) {
  std::vector<std::string> argv = {"cvrsplat-diff"};
  for (std::string& s : diff_argv(args)) argv.push_back(std::move(s));
  std::vector<char*> cargv;
  for (std::string& s : argv) cargv.push_back(s.data());
  cargv.push_back(nullptr);
  std::fflush(stdout);
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::string sibling = (self.parent_path() / "cvrsplat-diff").string();
    ::execv(sibling.c_str(), cargv.data());
  }
  ::execvp("cvrsplat-diff", cargv.data());
  std::fprintf(stderr,
               "cvrsplat diff: %s or %s is not a PNG; other formats need the cvrsplat-diff "
               "executable (OpenImageIO) beside cvrsplat or on PATH: %s\n",
               args.a.c_str(), args.b.c_str(), std::strerror(errno));
  return 2;
}

}  // namespace

Command add_diff(CLI::App& root) {
  auto* app = root.add_subcommand(
      "diff", "Compare two images (as RGBA), like idiff; PNG here, other formats via cvrsplat-diff");
  auto args = std::make_shared<DiffArgs>();
  add_diff_options(*app, *args);
  return {app, [args]() {
            using io::FileKind;
            // The report is on stdout, so the difference image cannot be.
            if (args->out == "-") {
              std::fprintf(stderr, "cvrsplat diff: -o - is not possible: the report goes to standard output\n");
              return 2;
            }
            // "-" (standard input) is read here, as a PNG: it cannot be sniffed
            // and then read again by cvrsplat-diff.
            const auto kind = [](const std::string& p) {
              return core::is_stdin_path(p) ? FileKind::png : io::sniff_png_file(p);
            };
            if (kind(args->a) == FileKind::other || kind(args->b) == FileKind::other) return exec_full_diff(*args);
            return run_diff(*args, io::read_rgba_png, "cvrsplat diff");
          }};
}

}  // namespace cvrsplat::cli
