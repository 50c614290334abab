#include "cli/view_options.h"

#include <sys/resource.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "cli/console.h"
#include "render/stage_stats.h"

namespace cvrsplat::cli {
namespace {

bool to_vec3(const std::vector<float>& v, core::Vec3f& out) {
  if (v.size() != 3) return false;
  out = {v[0], v[1], v[2]};
  return true;
}

// --light / --shadow-light: "shipped", "builtin" or x,y,z, the last
// normalised in double and stored as float32 as the game does (render/light.h).
bool to_light(const std::string& s, core::Vec3f& out) {
  if (s == "shipped") return out = render::kShippedLight, true;
  if (s == "builtin") return out = render::kBuiltinLight, true;
  double v[3];
  const char* p = s.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    errno = 0;
    v[i] = std::strtod(p, &end);
    if (end == p || errno == ERANGE) return false;
    p = end;
    if (i < 2 && *p++ != ',') return false;
  }
  if (*p) return false;
  const auto l = render::light_vector(v[0], v[1], v[2]);
  if (!l) return false;
  out = *l;
  return true;
}

}  // namespace

void add_view_options(CLI::App& app, ViewArgs& a) {
  app.add_option("--zoom", a.spec.zoom, "game zoom: scale 0.07*(zoom+16)/16, cell 100x75 scaled")
      ->capture_default_str()
      ->check(CLI::Range(-15, 1000));
  app.add_option("--scale", a.scale, "pixels per scene unit, replaces the zoom's scale")
      ->check(CLI::PositiveNumber);
  app.add_option("--scale-tweak", a.scale_tweak, "multiply the scale by N/D (unit tweaks, e.g. 10/8)");
  app.add_option("--lod", a.spec.lod, "force LOD N (default: the game's rule)")->check(CLI::NonNegativeNumber);
  app.add_option("--offset", a.offset, "x,y,z scene units added to every object location")
      ->delimiter(',')->expected(3);
  app.add_option("--anim", a.anim, "take the animation of this file by object index (A*.cvr)");
  const std::map<std::string, render::LightModel> models = {
      {"engine", render::LightModel::engine},
      {"lambert", render::LightModel::lambert},
      {"flat", render::LightModel::flat}};
  app.add_option("--light-model", a.spec.light_model, "engine | lambert | flat")
      ->transform(CLI::CheckedTransformer(models, CLI::ignore_case));
  app.add_option("--light", a.light,
                 "shading light: shipped (the game's 6,4,15, default) | builtin (the exe's -1,1,1) | x,y,z "
                 "(world frame, normalised); default with --smac: its system.txt");
  app.add_option("--shadow-light", a.shadow_light,
                 "shadow pass light: x,y,z | builtin | shipped (default builtin, as the game: not --light)");
  app.add_flag("--light-travels", a.spec.light_travels,
               "lambert: --light is the direction light travels (lit side faces -L)");
  app.add_option("--level", a.spec.level, "flat: the level of every voxel, 0..23")
      ->capture_default_str()->check(CLI::Range(0, 23));
  const std::map<std::string, render::SplatMode> splats = {{"engine", render::SplatMode::engine},
                                                           {"cover", render::SplatMode::cover}};
  app.add_option("--splat", a.spec.splat, "engine (1x1/2x2) | cover (hole-free projected cube)")
      ->transform(CLI::CheckedTransformer(splats, CLI::ignore_case));
  const std::map<std::string, render::ColourPath> colours = {
      {"palette", render::ColourPath::palette}, {"material", render::ColourPath::material}};
  app.add_option("--color", a.spec.colour, "palette | material (R5G5B5 MATERIAL table)")
      ->transform(CLI::CheckedTransformer(colours, CLI::ignore_case));
}

void add_batch_options(CLI::App& app, BatchArgs& a, const std::string& what) {
  app.add_option("-j,--jobs", a.jobs, "worker threads (default: every core)")->check(CLI::NonNegativeNumber);
  app.add_flag("--progress", a.progress, "one JSON line per finished " + what + " on stdout");
  app.add_flag("--no-progress", a.no_progress, "no progress bar, even on a terminal");
  app.add_flag("--stats", a.stats, "print where the time went: decode, prepare, splat, resolve, layout, PNG, I/O");
}

sheet::BatchOptions batch_options(const BatchArgs& a, const char* cmd) {
  sheet::BatchOptions bo;
  bo.jobs = a.jobs;
  render::enable_stage_stats(a.stats);
  const int cores = sheet::batch_threads(0);
  if (bo.jobs > cores) {
    note("%s: -j %d: using the %d core%s\n", cmd, bo.jobs, cores, cores == 1 ? "" : "s");
    bo.jobs = cores;
  }
  // --quiet: no bar, summary or warnings; --progress lines were asked for.
  bo.progress = a.progress                   ? sheet::Progress::lines
                : a.no_progress || quiet() ? sheet::Progress::none
                                           : sheet::Progress::automatic;
  bo.quiet = quiet();
  bo.warnings = !quiet();
  return bo;
}

void print_stats(const BatchArgs& a, const sheet::BatchReport& report, const char* cmd) {
  if (!a.stats) return;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double cpu = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  uint64_t bytes = 0;
  for (const auto& files : report.written)
    for (const auto& f : files) {
      std::error_code ec;
      const auto n = std::filesystem::file_size(f, ec);
      if (!ec) bytes += n;
    }
  const render::StageTotals t = render::stage_totals();
  const double wall = report.seconds > 0 ? report.seconds : 1e-9;
  std::fprintf(stderr,
               "%s: stats: wall %.3f s, cpu %.3f s (process); %lld views %.0f/s, %.3f G voxels %.3f G/s, "
               "%.2f MB written %.2f MB/s\n",
               cmd, report.seconds, cpu, report.views, double(report.views) / wall, double(t.voxels) * 1e-9,
               double(t.voxels) * 1e-9 / wall, double(bytes) * 1e-6, double(bytes) * 1e-6 / wall);
  std::fprintf(stderr, "%s: stats: %s\n", cmd, render::format_stage_stats(t).c_str());
}

void add_max_size_option(CLI::App& app, int& max_size) {
  app.add_option("--max-size", max_size, "largest canvas or sheet side in pixels (a larger one is an error)")
      ->capture_default_str()
      ->check(CLI::Range(1, 32768));  // 32768² RGBA pixels: 4 GiB, int-indexable
}

void add_shadow_options(CLI::App& app, bool& shadow, bool& composite) {
  app.add_flag("--shadow", shadow, "also NAME_shadow.png (+ JSON): the game's shadow");
  app.add_flag("--composite", composite, "also NAME_composite.png (+ JSON): unit over shadow");
}

bool finish_view_options(ViewArgs& a, const char* cmd) {
  render::ViewSpec& spec = a.spec;
  if (a.scale > 0) spec.scale = a.scale;
  if (!a.offset.empty() && !to_vec3(a.offset, spec.offset)) {
    std::fprintf(stderr, "%s: --offset takes x,y,z\n", cmd);
    return false;
  }
  if (!a.light.empty() && !to_light(a.light, spec.light)) {
    std::fprintf(stderr, "%s: --light takes shipped, builtin or x,y,z (not all 0)\n", cmd);
    return false;
  }
  if (!a.shadow_light.empty()) {
    core::Vec3f l;
    if (!to_light(a.shadow_light, l)) {
      std::fprintf(stderr, "%s: --shadow-light takes shipped, builtin or x,y,z (not all 0)\n", cmd);
      return false;
    }
    spec.shadow_light = l;
  }
  if (!a.scale_tweak.empty()) {
    int num = 0, den = 0;
    if (std::sscanf(a.scale_tweak.c_str(), "%d/%d", &num, &den) != 2 || num <= 0 || den <= 0) {
      std::fprintf(stderr, "%s: --scale-tweak takes N/D with N, D >= 1\n", cmd);
      return false;
    }
    spec.scale_num = num;
    spec.scale_den = den;
  }
  return true;
}

}  // namespace cvrsplat::cli
