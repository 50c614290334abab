// The idiff-shaped report of `cvrsplat diff` and `cvrsplat-diff` (cli/diff_run.h).
#include "cli/diff_run.h"

#include <cmath>
#include <cstdio>

#include "io/atomic_file.h"
#include "io/image_diff.h"
#include "io/png_io.h"

namespace cvrsplat::cli {
namespace {

std::string px(const render::Rgba8& p) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%d, %d, %d, %d)", p.r, p.g, p.b, p.a);
  return buf;
}

void print_report(const DiffArgs& args, const io::DiffStats& s) {
  static const char* channel = "RGBA";
  std::printf("Comparing \"%s\" and \"%s\"\n", args.a.c_str(), args.b.c_str());
  std::printf("  Size       = %dx%d vs %dx%d\n", s.width_a, s.height_a, s.width_b, s.height_b);
  if (!s.same_size()) {
    std::printf("  the sizes differ: pixels not compared\n");
    return;
  }
  std::printf("  Mean error = %.6g\n", s.mean_error);
  std::printf("  RMS error  = %.6g\n", s.rms_error);
  if (std::isinf(s.psnr)) std::printf("  Peak SNR   = inf\n");
  else std::printf("  Peak SNR   = %.4f dB\n", s.psnr);
  if (s.differing) {
    std::printf("  Max error  = %d @ (%d, %d, %c)  values are %s vs %s\n", s.max_error, s.max_at.x,
                s.max_at.y, channel[s.max_channel], px(s.max_at.a).c_str(), px(s.max_at.b).c_str());
    std::printf("  First diff @ (%d, %d)  values are %s vs %s\n", s.first.x, s.first.y,
                px(s.first.a).c_str(), px(s.first.b).c_str());
  } else {
    std::printf("  Max error  = 0\n");
  }
  std::printf("  %llu pixels (%.4g%%) differ\n", static_cast<unsigned long long>(s.differing),
              s.percent(s.differing));
  std::printf("  %llu pixels (%.4g%%) over %d\n", static_cast<unsigned long long>(s.failing),
              s.percent(s.failing), s.threshold);
}

}  // namespace

void add_diff_options(CLI::App& app, DiffArgs& args) {
  app.add_option("a", args.a, "first image (- reads a PNG from standard input)")->required();
  app.add_option("b", args.b, "second image (or -)")->required();
  app.add_option("--fail", args.threshold,
                 "a pixel fails when a channel differs by more than this (0..255)")
      ->check(CLI::Range(0, 255));
  app.add_option("--fail-count", args.fail_count, "allow this many failing pixels");
  app.add_option("--fail-percent", args.fail_percent, "allow this percentage of failing pixels")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("-o", args.out, "write a difference image (PNG) here when any pixel differs");
}

std::vector<std::string> diff_argv(const DiffArgs& args) {
  char percent[64];
  std::snprintf(percent, sizeof percent, "%.17g", args.fail_percent);
  std::vector<std::string> v = {args.a, args.b, "--fail", std::to_string(args.threshold),
                                "--fail-count", std::to_string(args.fail_count),
                                "--fail-percent", percent};
  if (!args.out.empty()) {
    v.push_back("-o");
    v.push_back(args.out);
  }
  return v;
}

int run_diff(const DiffArgs& args, const ImageReader& read, const char* program) {
  // Exit 2 for usage (-o naming an input), 1 for an input that is missing
  // or unreadable (the README's 1 for inputs).
  auto error = [program](const core::Error& e, int code) {
    std::fprintf(stderr, "%s: %s\n", program, e.to_string().c_str());
    return code;
  };
  if (!args.out.empty())
    for (const std::string* in : {&args.a, &args.b})
      if (auto st = io::check_not_input(args.out, *in); !st) return error(st.error(), 2);
  auto a = read(args.a);
  if (!a) return error(a.error(), 1);
  auto b = read(args.b);
  if (!b) return error(b.error(), 1);
  const io::DiffStats s = io::compare_images(*a, *b, args.threshold);
  print_report(args, s);
  if (!args.out.empty()) {
    if (s.same_size() && s.differing) {
      auto st = io::write_rgba_png(args.out, io::make_diff_image(*a, *b, args.threshold), 6);
      if (!st) return error(st.error(), 1);
      std::printf("  wrote %s (red: over %d, orange: within it)\n", args.out.c_str(), args.threshold);
    } else {
      std::printf("  no difference image written: %s\n",
                  s.same_size() ? "no pixel differs" : "the sizes differ");
    }
  }
  const bool ok = io::passes(s, args.fail_count, args.fail_percent);
  std::printf("%s\n", ok ? "PASS" : "FAILURE");
  return ok ? 0 : 1;
}

}  // namespace cvrsplat::cli
