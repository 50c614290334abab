// `cvrsplat convert IN OUT.cvr [--units-per-voxel X] [--lods N] [--material]
// [--name NAME] [--rotate K] [--bridge N]`: MagicaVoxel .vox (or another .cvr, whose chains
// are rebuilt) → .cvr, written atomically (io/atomic_file.h). Prints one line per LOD block with
// its voxel and jump-group counts.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/commands.h"
#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "import/vox_import.h"
#include "io/atomic_file.h"

namespace cvrsplat::cli {
namespace {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

Command add_convert(CLI::App& root) {
  auto* app = root.add_subcommand("convert", "Convert a MagicaVoxel .vox (or a .cvr) into a .cvr");
  struct Args {
    std::string in, out, name;
    float upp = 0;
    int lods = 1, rotate = 0, bridge = 0;
    bool material = false;
  };
  auto args = std::make_shared<Args>();
  app->add_option("input", args->in, "input .vox (versions 150/200) or .cvr")->required();
  app->add_option("output", args->out, "output .cvr")->required();
  app->add_option("--units-per-voxel", args->upp,
                  "voxel edge in scene units (default: 200 / the largest extent)")
      ->check(CLI::PositiveNumber);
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
            if (auto st = io::check_not_input(args->out, args->in); !st) {
              std::fprintf(stderr, "cvrsplat convert: %s\n", st.error().to_string().c_str());
              return 1;
            }
            core::Result<core::Model> model = core::Error{};
            const std::string name =
                args->name.empty() ? std::filesystem::path(args->in).stem().string() : args->name;
            if (lower_ext(args->in) == ".cvr") {
              model = core::load_cvr(args->in);
              if (model) core::add_lod_chain(*model, args->lods);
            } else {
              import::VoxImportOptions o;
              o.units_per_voxel = args->upp;
              o.lods = args->lods;
              o.material = args->material;
              o.name = name;
              o.rotate = args->rotate;
              model = import::load_vox(args->in, o);
            }
            if (!model) {
              std::fprintf(stderr, "cvrsplat convert: %s\n", model.error().to_string().c_str());
              return 1;
            }
            core::WriteStats st;
            core::WriteOptions wo;
            wo.bridge_steps = args->bridge;
            // A fresh O_EXCL|O_NOFOLLOW temporary beside OUT, synced and
            // renamed; removed on failure (io/atomic_file.h).
            auto bytes = core::write_cvr(*model, wo, &st);
            if (!bytes) bytes.error().file = args->out;
            auto ok = bytes ? io::write_file_atomic(args->out, *bytes) : core::Status(bytes.error());
            if (!ok) {
              std::fprintf(stderr, "cvrsplat convert: %s\n", ok.error().to_string().c_str());
              return 1;
            }
            std::printf("%s: %zu objects, %zu bytes\n", args->out.c_str(), model->objects.size(), st.bytes);
            for (const auto& b : st.blocks) {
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
