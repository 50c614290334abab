// `cvrsplat render FILE -o out.png [options]`: one view the way the game
// draws it (docs/render.md lists every option). Every flag maps to one field
// of render::ViewSpec; RGBA PNGs go through OpenImageIO, --indexed writes an
// 8-bit PNG with the model's palette (index 0 or the lowest unused index
// transparent, render/png_io.h).
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/cvr_read.h"
#include "render/atomic_file.h"
#include "render/png_io.h"
#include "render/render.h"

namespace cvrsplat::cli {
namespace {

struct RenderArgs {
  std::string input, output, anim;
  std::vector<float> offset, light, canvas;
  std::string scale_tweak;
  bool indexed = false;
  render::ViewSpec spec;
  float scale = 0;
};

bool to_vec3(const std::vector<float>& v, core::Vec3f& out) {
  if (v.size() != 3) return false;
  out = {v[0], v[1], v[2]};
  return true;
}

int run_render(RenderArgs& a) {
  render::ViewSpec& spec = a.spec;
  if (a.scale > 0) spec.scale = a.scale;
  if (!a.offset.empty() && !to_vec3(a.offset, spec.offset)) {
    std::fprintf(stderr, "render: --offset takes x,y,z\n");
    return 2;
  }
  if (!a.light.empty()) {
    core::Vec3f l;
    if (!to_vec3(a.light, l)) {
      std::fprintf(stderr, "render: --light takes x,y,z\n");
      return 2;
    }
    spec.light = l;
  }
  if (!a.canvas.empty()) {
    if (a.canvas.size() != 4 || a.canvas[0] < 1 || a.canvas[1] < 1) {
      std::fprintf(stderr, "render: --canvas takes W,H,AX,AY with W, H >= 1\n");
      return 2;
    }
    spec.canvas = render::Canvas{int(a.canvas[0]), int(a.canvas[1]), int(a.canvas[2]), int(a.canvas[3])};
  }
  if (!a.scale_tweak.empty()) {
    int num = 0, den = 0;
    if (std::sscanf(a.scale_tweak.c_str(), "%d/%d", &num, &den) != 2 || num <= 0 || den <= 0) {
      std::fprintf(stderr, "render: --scale-tweak takes N/D with N, D >= 1\n");
      return 2;
    }
    spec.scale_num = num;
    spec.scale_den = den;
  }
  if (auto st = render::check_not_input(a.output, a.input); !st.ok()) {
    std::fprintf(stderr, "render: %s\n", st.error().to_string().c_str());
    return 1;
  }
  auto model = core::load_cvr(a.input);
  if (!model.ok()) {
    std::fprintf(stderr, "render: %s\n", model.error().to_string().c_str());
    return 1;
  }
  core::Result<core::Model> anim = core::Error{};
  if (!a.anim.empty()) {
    anim = core::load_cvr(a.anim);
    if (!anim.ok()) {
      std::fprintf(stderr, "render: %s\n", anim.error().to_string().c_str());
      return 1;
    }
  }
  const render::Scene scene = render::Scene::of(*model, a.anim.empty() ? nullptr : &anim.value());
  const render::Frame frame =
      render::render_view(scene, spec, a.indexed ? render::kOutIndex : render::kOutRgba);
  if (frame.clip.clipped > 0)
    std::fprintf(stderr, "render: %llu of %llu voxels clipped by the %dx%d canvas (--fit grows it)\n",
                 static_cast<unsigned long long>(frame.clip.clipped),
                 static_cast<unsigned long long>(frame.clip.voxels), frame.canvas.width,
                 frame.canvas.height);
  const core::Status st =
      a.indexed ? render::write_indexed_png(a.output, frame.index, &frame.coverage, scene.rgb())
                : render::write_rgba_png(a.output, frame.rgba);
  if (!st.ok()) {
    std::fprintf(stderr, "render: %s\n", st.error().to_string().c_str());
    return 1;
  }
  return 0;
}

}  // namespace

Command add_render(CLI::App& root) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* app = root.add_subcommand("render", "Draw one view of a .cvr model the way the game does");
  app->add_option("FILE", a->input, "the .cvr file")->required();
  app->add_option("-o,--output", a->output, "output PNG (RGBA, or 8-bit with --indexed)")->required();
  app->add_option("--facing", a->spec.facing, "facing k: scene rotation Rz(k*45 deg), 0 shows +c1")
      ->capture_default_str();
  app->add_option("--frame", a->spec.frame, "animation frame (wraps)")->capture_default_str();
  app->add_option("--zoom", a->spec.zoom, "game zoom: scale 0.07*(zoom+16)/16, cell 100x75 scaled")
      ->capture_default_str()
      ->check(CLI::Range(-15, 1000));
  app->add_option("--scale", a->scale, "pixels per scene unit, replaces the zoom's scale")
      ->check(CLI::PositiveNumber);
  app->add_option("--scale-tweak", a->scale_tweak, "multiply the scale by N/D (unit tweaks, e.g. 10/8)");
  app->add_option("--lod", a->spec.lod, "force LOD N (default: the game's rule)")->check(CLI::NonNegativeNumber);
  app->add_option("--offset", a->offset, "x,y,z scene units added to every object location")
      ->delimiter(',')->expected(3);
  app->add_option("--anim", a->anim, "take the animation of this file by object index (A*.cvr)");
  const std::map<std::string, render::LightModel> models = {
      {"engine", render::LightModel::engine},
      {"lambert", render::LightModel::lambert},
      {"flat", render::LightModel::flat}};
  app->add_option("--light-model", a->spec.light_model, "engine | lambert | flat")
      ->transform(CLI::CheckedTransformer(models, CLI::ignore_case));
  app->add_option("--light", a->light, "x,y,z light vector, world frame (default -1,1,1 /sqrt 3)")
      ->delimiter(',')->expected(3);
  app->add_flag("--light-travels", a->spec.light_travels,
                "lambert: --light is the direction light travels (lit side faces -L)");
  app->add_option("--level", a->spec.level, "flat: the level of every voxel, 0..23")
      ->capture_default_str()->check(CLI::Range(0, 23));
  const std::map<std::string, render::SplatMode> splats = {{"engine", render::SplatMode::engine},
                                                           {"cover", render::SplatMode::cover}};
  app->add_option("--splat", a->spec.splat, "engine (1x1/2x2) | cover (hole-free projected cube)")
      ->transform(CLI::CheckedTransformer(splats, CLI::ignore_case));
  const std::map<std::string, render::ColourPath> colours = {
      {"palette", render::ColourPath::palette}, {"material", render::ColourPath::material}};
  app->add_option("--color", a->spec.colour, "palette | material (R5G5B5 MATERIAL table)")
      ->transform(CLI::CheckedTransformer(colours, CLI::ignore_case));
  app->add_flag("--indexed", a->indexed, "write an 8-bit PNG with the model's palette");
  app->add_flag("--fit", a->spec.fit, "grow the canvas to the extent over all facings and frames");
  app->add_option("--canvas", a->canvas, "W,H,AX,AY: explicit canvas and anchor")->delimiter(',')->expected(4);
  return Command{app, [a] { return run_render(*a); }};
}

}  // namespace cvrsplat::cli
