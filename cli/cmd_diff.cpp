// `cvrsplat diff A.png B.png [--fail N] [--fail-count N] [--fail-percent P] [-o diff.png]`:
// compares two PNGs as RGBA (io/image_diff.h) and prints a report shaped
// like OpenImageIO's idiff. Exit 0 PASS, 1 FAILURE (including different
// sizes) or an input missing or unreadable (the README's 1 for inputs), 2
// usage (-o naming an input).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "io/image_diff.h"
#include "io/png_io.h"

namespace cvrsplat::cli {
namespace {

struct Args {
  std::string a, b, out;
  int threshold = 0;
  uint64_t fail_count = 0;
  double fail_percent = 0;
};

std::string px(const render::Rgba8& p) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%d, %d, %d, %d)", p.r, p.g, p.b, p.a);
  return buf;
}

void print_report(const Args& args, const io::DiffStats& s) {
  static const char* channel = "RGBA";
  std::printf("Comparing \"%s\" and \"%s\"\n", core::printable(args.a).c_str(),
              core::printable(args.b).c_str());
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

int run(const Args& args) {
  if (!args.out.empty()) {
    for (const std::string* in : {&args.a, &args.b}) {
      auto st = io::check_not_input(args.out, *in);
      if (!st) {
        std::fprintf(stderr, "cvrsplat diff: %s\n", st.error().to_string().c_str());
        return 2;
      }
    }
  }
  auto a = io::read_rgba_png(args.a);
  auto b = a ? io::read_rgba_png(args.b) : core::Result<render::ImageRgba8>(a.error());
  if (!b) {
    std::fprintf(stderr, "cvrsplat diff: %s\n", b.error().to_string().c_str());
    return 1;
  }
  const io::DiffStats s = io::compare_images(*a, *b, args.threshold);
  print_report(args, s);
  if (!args.out.empty()) {
    if (s.same_size() && s.differing) {
      auto st = io::write_rgba_png(args.out, io::make_diff_image(*a, *b, args.threshold), 6);
      if (!st) {
        std::fprintf(stderr, "cvrsplat diff: %s\n", st.error().to_string().c_str());
        return 1;
      }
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

}  // namespace

Command add_diff(CLI::App& root) {
  auto* app = root.add_subcommand("diff", "Compare two PNG images (as RGBA), like idiff");
  auto args = std::make_shared<Args>();
  app->add_option("a", args->a, "first image")->required();
  app->add_option("b", args->b, "second image")->required();
  app->add_option("--fail", args->threshold,
                  "a pixel fails when a channel differs by more than this (0..255)")
      ->check(CLI::Range(0, 255));
  app->add_option("--fail-count", args->fail_count, "allow this many failing pixels");
  app->add_option("--fail-percent", args->fail_percent, "allow this percentage of failing pixels")
      ->check(CLI::Range(0.0, 100.0));
  app->add_option("-o", args->out, "write a difference image here when any pixel differs");
  return {app, [args]() { return run(*args); }};
}

}  // namespace cvrsplat::cli
