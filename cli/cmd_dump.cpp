// `cvrsplat dump FILE --object I --lod K`: one line per voxel in stream
// order (STOP entries are not voxels): "x y z normal colour".
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "core/cvr_read.h"
#include "core/text.h"
#include "io/atomic_file.h"

namespace cvrsplat::cli {

Command add_dump(CLI::App& root) {
  auto* app = root.add_subcommand("dump", "Print the voxels of one LOD block, one per line");
  struct Args {
    std::string file;
    size_t object = 0;
    size_t lod = 0;
  };
  auto args = std::make_shared<Args>();
  app->add_option("file", args->file, ".cvr file")->required();
  app->add_option("--object", args->object, "object index (file order)")->default_val(0);
  app->add_option("--lod", args->lod, "LOD block index (0 = finest)")->default_val(0);
  return {app, [args]() -> int {
            auto m = core::load_cvr(args->file);
            if (!m) {
              std::fprintf(stderr, "cvrsplat dump: %s\n", m.error().to_string().c_str());
              return 1;
            }
            if (args->object >= m->objects.size()) {
              std::fprintf(stderr, "cvrsplat dump: %s has %zu objects, --object %zu is out of range\n",
                           core::printable(args->file).c_str(), m->objects.size(), args->object);
              return 2;
            }
            const auto& obj = m->objects[args->object];
            if (args->lod >= obj.lods.size()) {
              std::fprintf(stderr, "cvrsplat dump: object %zu (%s) has %zu LOD blocks, --lod %zu is out of range\n",
                           args->object, core::printable(obj.name).c_str(), obj.lods.size(), args->lod);
              return 2;
            }
            const auto& v = obj.lods[args->lod].voxels;
            std::string out;
            out.reserve(v.size() * 20);
            char line[64];
            for (size_t i = 0; i < v.size(); ++i) {
              const int n = std::snprintf(line, sizeof line, "%d %d %d %u %u\n", v.x[i], v.y[i], v.z[i],
                                          unsigned(v.normal[i]), unsigned(v.colour[i]));
              out.append(line, size_t(n));
            }
            // Written and checked as render -o - writes its PNG: a full disk or a
            // closed pipe is exit 1 with the reason, not a silently short listing.
            const auto st = io::write_stdout({reinterpret_cast<const uint8_t*>(out.data()), out.size()});
            if (!st) {
              std::fprintf(stderr, "cvrsplat dump: %s\n", st.error().to_string().c_str());
              return 1;
            }
            return 0;
          }};
}

}  // namespace cvrsplat::cli
