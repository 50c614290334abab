#include "cli/console.h"

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "io/atomic_file.h"

namespace cvrsplat::cli {
namespace {

bool g_quiet = false;  // set once while parsing, before any command runs

}  // namespace

void add_quiet_flag(CLI::App& app) {
  app.add_flag("-q,--quiet", g_quiet, "no progress, notes, warnings or summaries; errors still print");
}

bool quiet() { return g_quiet; }

void note(const char* format, ...) {
  if (g_quiet) return;
  va_list args;
  va_start(args, format);
  std::vfprintf(stderr, format, args);
  va_end(args);
}

void summary(const char* format, ...) {
  if (g_quiet) return;
  va_list args;
  va_start(args, format);
  std::vprintf(format, args);
  va_end(args);
}

bool folder_output_ok(const char* cmd, const std::string& out) {
  if (out != "-") return true;
  std::fprintf(stderr,
               "%s: -o takes a folder: a sheet is a PNG and its JSON (and layers), which one stream cannot "
               "hold; cvrsplat render -o - writes one view's PNG to standard output\n",
               cmd);
  return false;
}

int finish_stdout(const std::string& cmd, int code) {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int err = errno;
  if (flushed && !std::ferror(stdout)) return code;
  // fflush's errno names the failure; an earlier failed write left only the
  // stream's error flag, and its errno is long gone.
  std::fprintf(stderr, "cvrsplat %s: %s: write: %s\n", cmd.c_str(), io::kStdoutLabel,
               !flushed && err != 0 ? std::strerror(err) : "an earlier write failed");
  return code == 0 ? 1 : code;
}

}  // namespace cvrsplat::cli
