// `cvrsplat render FILE -o out.png [options]`: one view the way the game
// draws it (docs/render.md lists every option). Every flag maps to one field
// of render::ViewSpec. The RGBA image of the palette colour path is written
// as a palette PNG with the same pixels (--png-rgba: truecolour); --indexed
// writes an 8-bit PNG with the model's palette (index 0 or the lowest
// unused index transparent, io/png_io.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/console.h"
#include "cli/view_options.h"
#include "core/cvr_read.h"
#include "io/atomic_file.h"
#include "io/png_io.h"
#include "render/render.h"
#include "render/scene_warnings.h"

namespace cvrsplat::cli {
namespace {

struct RenderArgs {
  std::string input, output;
  std::vector<float> canvas;
  bool indexed = false, png_rgba = false;
  int max_size = render::kDefaultMaxSize;
  bool allow_empty = false;
  ViewArgs view;  // the options shared with `sheet` (cli/view_options.h)
};

int run_render(RenderArgs& a) {
  if (!finish_view_options(a.view, "render")) return 2;
  render::ViewSpec& spec = a.view.spec;
  if (!a.canvas.empty()) {
    // Held to ±1e9 so that the int conversion is defined; the size limit
    // (--max-size) is checked with the other canvases below.
    const bool in_range = a.canvas.size() == 4 && std::all_of(a.canvas.begin(), a.canvas.end(), [](float v) {
      return std::isfinite(v) && std::fabs(v) <= 1e9f;
    });
    if (!in_range || a.canvas[0] < 1 || a.canvas[1] < 1) {
      std::fprintf(stderr, "render: --canvas takes W,H,AX,AY with W, H >= 1 (each at most 1e9 in size)\n");
      return 2;
    }
    spec.canvas = render::Canvas{int(a.canvas[0]), int(a.canvas[1]), int(a.canvas[2]), int(a.canvas[3])};
  }
  const bool to_stdout = io::is_stdout_path(a.output);
  if (auto st = to_stdout ? core::Status(core::Ok{}) : io::check_not_input(a.output, a.input); !st) {
    std::fprintf(stderr, "render: %s\n", st.error().to_string().c_str());
    return 1;
  }
  auto model = core::load_cvr(a.input);
  if (!model.ok()) {
    std::fprintf(stderr, "render: %s\n", model.error().to_string().c_str());
    return 1;
  }
  core::Result<core::Model> anim = core::Error{};
  if (!a.view.anim.empty()) {
    anim = core::load_cvr(a.view.anim);
    if (!anim.ok()) {
      std::fprintf(stderr, "render: %s\n", anim.error().to_string().c_str());
      return 1;
    }
  }
  const render::Scene scene = render::Scene::of(*model, a.view.anim.empty() ? nullptr : &anim.value());
  for (const std::string& w : render::scene_warnings(scene))
    note("render: %s: warning: %s\n", core::input_label(a.input).c_str(), w.c_str());
  // The canvas (explicit, the cell, or --fit's) is sized and checked before
  // any pixel is allocated; rendering then takes it as given.
  render::PreparedView scratch;
  const auto canvas = render::resolve_canvas_within(scene, spec, a.max_size, scratch);
  if (!canvas) {
    std::fprintf(stderr, "render: %s\n", canvas.error().to_string().c_str());
    return 1;
  }
  spec.canvas = *canvas;
  spec.fit = false;
  render::Frame frame;
  render::render_view(scene, spec, scratch, frame, a.indexed ? render::kOutIndex : render::kOutRgba);
  if (!a.allow_empty && !render::any_pixel(frame.coverage, [](uint8_t c) { return c != 0; })) {
    std::fprintf(stderr, "render: %s: nothing to draw: no voxel is visible in this view (an animation-only "
                 "or empty model?); --allow-empty writes the empty image\n", core::input_label(a.input).c_str());
    return 1;
  }
  if (frame.clip.clipped > 0)
    note("render: %llu of %llu voxels clipped by the %dx%d canvas (--fit grows it)\n",
         static_cast<unsigned long long>(frame.clip.clipped), static_cast<unsigned long long>(frame.clip.voxels),
         frame.canvas.width, frame.canvas.height);
  // The image is a palette PNG with the same RGBA pixels unless --png-rgba (io/png_io.h): from
  // the indices it drew on the palette path, by counting its values on the 16-bit path (RGBA over
  // 256). `-o -`: the bytes the file would hold, on stdout.
  const bool palette_path = spec.colour == render::ColourPath::palette;
  auto png = a.indexed     ? io::encode_indexed_png(frame.index, &frame.coverage, scene.rgb())
             : a.png_rgba  ? io::encode_rgba_png(frame.rgba)
             : palette_path ? io::encode_rgba_png_as_palette(frame.rgba, {frame.index, frame.coverage, scene.rgb()})
                            : io::encode_rgba_png_counted(frame.rgba);
  core::Status st = core::Ok{};
  if (!png) {
    st = png.error();
    if (!to_stdout) st.error().file = a.output;
  } else {
    st = to_stdout ? io::write_stdout(*png) : io::write_file_atomic(a.output, *png);
  }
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
  app->add_option("FILE", a->input, "the .cvr file (- reads standard input)")->required();
  app->add_option("-o,--output", a->output, "output PNG (RGBA, or 8-bit with --indexed); - writes it to standard output")
      ->required();
  app->add_option("--facing", a->view.spec.facing, "facing k: scene rotation Rz(k*45 deg), 0 shows +c1")
      ->capture_default_str();
  app->add_option("--frame", a->view.spec.frame, "animation frame (wraps)")->capture_default_str();
  add_view_options(*app, a->view);
  app->add_flag("--indexed", a->indexed, "write an 8-bit PNG with the model's palette");
  app->add_flag("--png-rgba", a->png_rgba,
                "write a truecolour PNG (colour type 6); by default the palette colour path's image is an "
                "8-bit palette PNG with the same pixels");
  app->add_flag("--fit", a->view.spec.fit, "grow the canvas to the extent over all facings and frames");
  app->add_flag("--allow-empty", a->allow_empty, "write the image even when nothing is drawn (else exit 1)");
  app->add_option("--canvas", a->canvas, "W,H,AX,AY: explicit canvas and anchor")->delimiter(',')->expected(4);
  add_max_size_option(*app, a->max_size);
  return Command{app, [a] { return run_render(*a); }};
}

}  // namespace cvrsplat::cli
