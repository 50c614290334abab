// `cvrsplat convert IN OUT [options]`, written atomically:
// - IN.vox → OUT.cvr [--units-per-voxel X | --span UNITS | --size PX | --like FILE.cvr]
//   [--lods N] [--material] [--name NAME] [--rotate K] [--bridge N]: MagicaVoxel import
//   (a .cvr input has its chains rebuilt), by default scaled to fit the VB chassis's
//   45×26 px at zoom 0; prints the screen size and one line per LOD block with its
//   voxel and jump-group counts;
// - IN.cvr → OUT.vox [--meta M]: MagicaVoxel export plus the sidecar (default
//   OUT.cvrmeta.json) that makes the way back lossless (docs/vox-export.md);
// - IN.vox → OUT.cvr --meta M: the unit rebuilt from the .vox and its sidecar.
#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/console.h"
#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "core/text.h"
#include "import/cvr_meta.h"
#include "import/vox_export.h"
#include "import/vox_import.h"
#include "import/vox_rebuild.h"
#include "io/atomic_file.h"
#include "render/screen_size.h"

namespace cvrsplat::cli {
namespace {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

int fail(const core::Error& e) {
  std::fprintf(stderr, "cvrsplat convert: %s\n", e.to_string().c_str());
  return 1;
}

core::Status write_text(const std::string& path, const std::string& text) {
  return io::write_file_atomic(path, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
}

// The input, read once: "-" is standard input, which cannot be read twice
// (core/file_read.h), so every path below decodes these bytes.
struct Input {
  std::string label;  // "<stdin>" for "-"
  std::vector<uint8_t> bytes;
};

// .cvr → .vox and its sidecar.
int export_vox(const Input& in, const std::string& out, std::string meta) {
  auto model = core::read_cvr(in.bytes, in.label);
  if (!model) return fail(model.error());
  auto ex = import::export_vox(*model);
  if (!ex) { ex.error().file = in.label; return fail(ex.error()); }
  auto text = import::meta_json(ex->meta);
  if (!text) { text.error().file = in.label; return fail(text.error()); }
  if (meta.empty()) meta = import::meta_path_for(out);
  if (auto st = io::write_file_atomic(out, ex->vox); !st) return fail(st.error());
  if (auto st = write_text(meta, *text); !st) return fail(st.error());
  size_t with_geometry = 0;
  for (const auto& o : model->objects) with_geometry += !o.lods.empty();
  summary("%s: %zu objects with geometry as %zu models, %zu bytes; sidecar %s (%zu bytes)\n", out.c_str(),
          with_geometry, ex->models, ex->vox.size(), meta.c_str(), text->size());
  return 0;
}

// .vox + sidecar → .cvr.
core::Result<core::Model> rebuild(const Input& in, const std::string& meta_path) {
  auto text = core::read_file_bytes(meta_path);
  if (!text) return text.error();
  auto meta = import::parse_meta(std::string(text->begin(), text->end()), meta_path);
  if (!meta) return meta.error();
  auto scene = import::parse_vox(in.bytes, in.label);
  if (!scene) return scene.error();
  auto model = import::rebuild_from_vox(*scene, *meta);
  if (!model) model.error().file = in.label;
  return model;
}

// upp = UNITS / the scene's largest extent in voxels (over every object's LOD 0),
// the importer's own rule with 200 replaced (vox_import.h).
void set_span(core::Model& m, float units) {
  int lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (const auto& o : m.objects)
    if (!o.lods.empty())
      for (size_t i = 0; i < o.lods[0].voxels.size(); ++i) {
        const int p[3] = {o.lods[0].voxels.x[i], o.lods[0].voxels.y[i], o.lods[0].voxels.z[i]};
        for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], p[a]); hi[a] = std::max(hi[a], p[a]); }
      }
  int extent = 1;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, hi[a] - lo[a] + 1);
  for (auto& o : m.objects)
    if (!o.lods.empty()) o.lods[0].units_per_voxel = units / float(extent);
}

}  // namespace

Command add_convert(CLI::App& root) {
  auto* app = root.add_subcommand("convert", "Convert a MagicaVoxel .vox (or a .cvr) into a .cvr");
  struct Args {
    std::string in, out, name;
    float upp = 0, span = 0;
    int size = 0;
    std::string like;
    int lods = 1, rotate = 0, bridge = 0;
    bool material = false;
    std::string meta;
  };
  auto args = std::make_shared<Args>();
  app->add_option("input", args->in, "input .vox (versions 150/200) or .cvr; - reads standard input (the format by its first bytes)")->required();
  app->add_option("output", args->out, "output .cvr, or .vox to export a .cvr")->required();
  app->add_option("--meta", args->meta,
                  "the sidecar: written by a .cvr -> .vox export (default OUTPUT.cvrmeta.json), "
                  "read by .vox -> .cvr to rebuild the unit it came from");
  auto* upp_opt = app->add_option("--units-per-voxel", args->upp,
                  "voxel edge in scene units (default: chassis-sized, see --like)")
      ->check(CLI::PositiveNumber);
  auto* span = app->add_option("--span", args->span,
                               "the largest extent spans UNITS scene units (upp = UNITS / voxels; "
                               "200 was the default before --size)")
                   ->check(CLI::PositiveNumber);
  auto* size = app->add_option("--size", args->size, "the longest screen side at zoom 0, in px")
                   ->check(CLI::Range(1, 4096));
  auto* like = app->add_option("--like", args->like,
                               "fit the screen size at zoom 0 of this .cvr (default: the VB chassis, 45x26 px)")
                   ->check(CLI::ExistingFile);
  upp_opt->excludes(span)->excludes(size)->excludes(like);
  span->excludes(size)->excludes(like);
  size->excludes(like);
  app->add_option("--lods", args->lods, "LOD levels, each 1.3x coarser (default 1)")->check(CLI::Range(1, 16));
  app->add_flag("--material", args->material, "also write the 16-bit MATERIAL table");
  app->add_option("--name", args->name, "DB/palette/scene name (default: the input's file name)");
  app->add_option("--rotate", args->rotate,
                  "quarter turns about the vertical axis, (c0,c1) -> (-c1,c0) each, as facing 2K turns (default 0)");
  app->add_option("--bridge", args->bridge,
                  "join walks through up to N-1 voxels plotted again, as the game's exporter did "
                  "(fewer jump groups; 0 = every voxel once, the default; 12 is a good value)")
      ->check(CLI::Range(0, 255));
  return {app, [args]() -> int {
            // The output is a .cvr (or a .vox exported from one): another
            // extension (x.png) would put those bytes under a name that promises
            // something else.
            if (lower_ext(args->out) != ".cvr" && lower_ext(args->out) != ".vox") {
              std::fprintf(stderr, "cvrsplat convert: the output %s must end in .cvr (or .vox)\n",
                           core::printable(args->out).c_str());
              return 2;
            }
            // Never rewrite the input, by name or through a link (same inode).
            const bool from_stdin = core::is_stdin_path(args->in);
            if (auto st = from_stdin ? core::Status(core::Ok{}) : io::check_not_input(args->out, args->in); !st) {
              std::fprintf(stderr, "cvrsplat convert: %s\n", st.error().to_string().c_str());
              return 1;
            }
            core::Result<core::Model> model = core::Error{};
            const std::string name = !args->name.empty() ? args->name
                                     : from_stdin        ? std::string("stdin")
                                                         : std::filesystem::path(args->in).stem().string();
            const bool out_vox = lower_ext(args->out) == ".vox";
            const bool import_options = args->upp > 0 || args->span > 0 || args->size > 0 ||
                                        !args->like.empty() || args->lods != 1 || args->material ||
                                        !args->name.empty() || args->rotate != 0;
            if ((out_vox || !args->meta.empty()) && import_options) {
              std::fprintf(stderr, "cvrsplat convert: --units-per-voxel, --span, --size, --like, --lods, --material, --name "
                                   "and --rotate "
                                   "are for .vox imports without --meta\n");
              return 2;
            }
            const auto needs_cvr = [] {
              std::fprintf(stderr, "cvrsplat convert: a .vox output needs a .cvr input\n");
              return 2;
            };
            if (out_vox && !from_stdin && lower_ext(args->in) != ".cvr") return needs_cvr();
            auto read = core::read_file_bytes(args->in);
            if (!read) return fail(read.error());
            const Input in{core::input_label(args->in), std::move(*read)};
            // Standard input has no extension: its first bytes say which format
            // it is (a .cvr starts with the FILE tag "CVR\0", cvr-format §1.1).
            const bool in_cvr = from_stdin ? in.bytes.size() >= 4 && std::equal(in.bytes.begin(), in.bytes.begin() + 4,
                                                                                "CVR")
                                           : lower_ext(args->in) == ".cvr";
            if (out_vox && !in_cvr) return needs_cvr();
            const bool keep_chains = !out_vox && !args->meta.empty();
            if (out_vox) return export_vox(in, args->out, args->meta);
            if (keep_chains) {
              model = rebuild(in, args->meta);
            } else if (in_cvr) {
              model = core::read_cvr(in.bytes, in.label);
              if (model) core::add_lod_chain(*model, args->lods);
            } else {
              import::VoxImportOptions o;
              o.units_per_voxel = args->upp;
              o.lods = args->span > 0 ? 1 : args->lods;  // --span: the chain follows the new upp
              o.material = args->material;
              o.name = name;
              o.rotate = args->rotate;
              model = import::vox_model(in.bytes, in.label, o);
              if (model && args->span > 0) {
                set_span(*model, args->span);
                core::add_lod_chain(*model, args->lods);
              }
            }
            if (!model) return fail(model.error());
            const bool fit = args->size > 0 || !args->like.empty() || (!in_cvr && !keep_chains && args->upp <= 0 && args->span <= 0);
            if (fit) {
              render::ScreenSize target = render::kChassisSize;
              if (args->size > 0) target = {args->size, args->size};
              if (!args->like.empty()) {
                auto like = core::load_cvr(args->like);
                if (!like) return fail(like.error());
                target = render::screen_size(*like);
              }
              auto got = render::fit_scale(*model, target);
              if (!got) { got.error().file = in.label; return fail(got.error()); }
              summary("scaled to %dx%d px at zoom 0 (target %dx%d): %.6g units per voxel\n", got->width,
                      got->height, target.width, target.height,
                      model->objects.empty() || model->objects[0].lods.empty()
                          ? 0.0 : double(model->objects[0].lods[0].units_per_voxel));
            }
            core::WriteStats st;
            core::WriteOptions wo;
            wo.bridge_steps = args->bridge;
            // A fresh O_EXCL|O_NOFOLLOW temporary beside OUT, synced and
            // renamed; removed on failure (io/atomic_file.h).
            wo.keep_chains = keep_chains;  // the rebuilt chains are the unit's own
            auto bytes = core::write_cvr(*model, wo, &st);
            if (!bytes) bytes.error().file = args->out;
            auto ok = bytes ? io::write_file_atomic(args->out, *bytes) : core::Status(bytes.error());
            if (!ok) return fail(ok.error());
            summary("%s: %zu objects, %zu bytes\n", core::printable(args->out).c_str(), model->objects.size(), st.bytes);
            for (const auto& b : st.blocks) {
              if (quiet()) break;  // the per-block lines belong to the summary
              std::printf("  object %zu lod %zu: %zu voxels, %s", b.object, b.lod, b.voxels,
                          b.groups ? (std::to_string(b.groups) + " jump groups").c_str() : "one chain");
              if (b.repeats) std::printf(", %zu plotted again by bridges", b.repeats);
              if (b.count_raised) std::printf(" (header count set to all %u entries so the game draws every group)", b.declared);
              std::printf("\n");
            }
            return 0;
          }};
}

}  // namespace cvrsplat::cli
