// `cvrsplat info [--json|--jsonl] FILE...`: the chunk tree (as in the seed
// text's appendix) and a summary of the decoded model; or as JSON: one
// object for one file, one array for several (a file that fails is
// {"file", "error"} in it), or with --jsonl one object per line.
#include <charconv>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/chunks.h"
#include "core/cvr_read.h"
#include "core/text.h"
#include "io/json_text.h"
#include "render/screen_size.h"

namespace cvrsplat::cli {
namespace {

using nlohmann::json;

json vec(const core::Vec3s& v) { return json::array({v[0], v[1], v[2]}); }

// A float32 as the number that prints in its shortest round-trip form
// (10.1, not the double 10.100000381469727).
json shortest(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return json::parse(std::string_view(buf, size_t(r.ptr - buf)));
}

std::vector<size_t> hidden_frames(const core::Object& o) {
  std::vector<size_t> out;
  for (size_t f = 0; f < o.anim.flags.size(); ++f)
    if (o.anim.flags[f] & 0x80) out.push_back(f);  // engine-render §0: bit 0x80 hides
  return out;
}

json to_json(const std::string& file, const core::Model& m) {
  json j;
  j["file"] = file;
  j["version"] = shortest(m.version);
  j["db_name"] = m.db_name;
  j["palette_name"] = m.palette_name;
  j["scene_name"] = m.scene_name;
  j["first_index"] = m.first_index;
  j["last_index"] = m.last_index;
  j["declared_objects"] = m.declared_objects;
  j["frames"] = m.frames;
  j["material"] = m.material.has_value();
  const render::ScreenSize px = render::screen_size(m);
  j["screen_size_zoom0"] = {px.width, px.height};
  json objs = json::array();
  for (const auto& o : m.objects) {
    json jo;
    jo["name"] = o.name;
    json lods = json::array();
    for (const auto& b : o.lods) {
      lods.push_back({{"flags", b.flags},
                      {"units_per_voxel", shortest(b.units_per_voxel)},
                      {"bbox_min", vec(b.bbox_min)},
                      {"bbox_extent", vec(b.bbox_extent)},
                      {"start", vec(b.start)},
                      {"declared_count", b.declared_count},
                      {"voxels", b.voxels.size()},
                      {"jump_groups", b.jump_groups() ? b.chains.size() : 0},
                      {"groups_drawn_by_engine", b.jump_groups() ? b.chains_drawn_by_engine() : 0},
                      {"fills_bbox", b.fills_bbox()}});
    }
    jo["lods"] = lods;
    jo["hidden_frames"] = hidden_frames(o);
    objs.push_back(jo);
  }
  j["objects"] = objs;
  json unk = json::array();
  for (const auto& u : m.unknown_chunks) unk.push_back({{"tag", u.tag}, {"offset", u.offset}, {"size", u.size}});
  j["unknown_chunks"] = unk;
  return j;
}

// Names, chunk strings and the file name come from outside: every one is
// printed through core::printable (valid UTF-8, control characters escaped).
void print_tree(const std::string& file, const std::vector<core::ChunkNode>& tree) {
  for (const auto& n : tree) {
    std::string line(size_t(4 * n.depth), ' ');
    if (n.depth == 0) line = core::printable(file) + " ";
    line += "CVRCHUNK_" + std::string(core::tag_name(n.tag));
    if (core::tag_name(n.tag) == "UNKNOWN") {
      char t[16];
      std::snprintf(t, sizeof t, "(%08x)", n.tag);
      line += t;
    }
    if (core::is_string_chunk(n.tag)) line += " \"" + core::printable(n.text) + "\" ";
    else if (!n.text.empty()) line += " (" + core::printable(n.text) + ") ";
    char buf[40];
    std::snprintf(buf, sizeof buf, " %08llX %08x", static_cast<unsigned long long>(n.offset), n.size);
    std::printf("%s%s\n", line.c_str(), buf);
  }
}

void print_summary(const core::Model& m) {
  std::printf("version %.1f  db \"%s\"  palette \"%s\"  scene \"%s\"\n", m.version,
              core::printable(m.db_name).c_str(), core::printable(m.palette_name).c_str(),
              core::printable(m.scene_name).c_str());
  std::printf("colours %u..%u  MATERIAL %s  objects %zu (declared %u)  frames %u\n", m.first_index,
              m.last_index, m.material ? "yes" : "no", m.objects.size(), m.declared_objects, m.frames);
  bool all_fill = true;
  for (size_t i = 0; i < m.objects.size(); ++i) {
    const auto& o = m.objects[i];
    std::printf("  [%zu] %s%s\n", i, core::printable(o.name).c_str(), o.lods.empty() ? "  (no geometry)" : "");
    for (size_t k = 0; k < o.lods.size(); ++k) {
      const auto& b = o.lods[k];
      all_fill &= b.fills_bbox();
      std::printf("      lod %zu: %.4g units/voxel, bbox min (%d,%d,%d) extent (%d,%d,%d), %zu voxels",
                  k, b.units_per_voxel, b.bbox_min[0], b.bbox_min[1], b.bbox_min[2], b.bbox_extent[0],
                  b.bbox_extent[1], b.bbox_extent[2], b.voxels.size());
      if (b.jump_groups()) {
        std::printf(", %zu jump groups", b.chains.size());
        if (b.chains_drawn_by_engine() < b.chains.size())
          std::printf(" (the game draws only the first %zu: header count %u)", b.chains_drawn_by_engine(),
                      b.declared_count);
      }
      std::printf("\n");
    }
    const auto hidden = hidden_frames(o);
    if (!hidden.empty()) {
      std::printf("      hidden in frames");
      for (size_t f : hidden) std::printf(" %zu", f);
      std::printf("\n");
    }
  }
  std::printf("every LOD block fills its declared bbox: %s\n", all_fill ? "yes" : "no");
  const render::ScreenSize px = render::screen_size(m);
  std::printf("screen size at zoom 0: %dx%d px (frame 0, all 8 facings)\n", px.width, px.height);
  for (const auto& u : m.unknown_chunks)
    std::printf("skipped unknown chunk %08x at 0x%llx (%u bytes)\n", u.tag,
                static_cast<unsigned long long>(u.offset), u.size);
}

}  // namespace

Command add_info(CLI::App& root) {
  auto* app = root.add_subcommand("info", "Print the chunk tree and a summary of .cvr files");
  struct Args {
    std::vector<std::string> files;
    bool json = false, jsonl = false;
  };
  auto args = std::make_shared<Args>();
  app->add_option("files", args->files, ".cvr files (- reads standard input)")->required();
  auto* as_json = app->add_flag("--json", args->json, "JSON: one object, or one array for several files");
  app->add_flag("--jsonl", args->jsonl, "JSON Lines: one object per file and line")->excludes(as_json);
  return {app, [args]() -> int {
            int status = 0;
            const bool array = args->json && args->files.size() > 1;
            json all = json::array();
            for (const auto& path : args->files) {
              const std::string file = core::input_label(path);  // "-" reads stdin: "<stdin>"
              auto bytes = core::read_file_bytes(path);
              auto model = bytes ? core::read_cvr(*bytes, file) : core::Result<core::Model>(bytes.error());
              if (!model) {
                std::fprintf(stderr, "cvrsplat info: %s\n", model.error().to_string().c_str());
                if (array || args->jsonl) {
                  const json failed{{"file", file}, {"error", model.error().to_string()}};
                  if (array) all.push_back(failed);
                  else std::printf("%s\n", io::json_text(failed).c_str());
                }
                status = 1;
                continue;
              }
              if (args->json || args->jsonl) {
                json j = to_json(file, *model);
                if (array) all.push_back(std::move(j));
                else std::printf("%s\n", io::json_text(j, args->jsonl ? -1 : 1).c_str());
                continue;
              }
              auto tree = core::chunk_tree(*bytes, file);
              if (!tree) {
                std::fprintf(stderr, "cvrsplat info: %s\n", tree.error().to_string().c_str());
                status = 1;
                continue;
              }
              print_tree(file, *tree);
              print_summary(*model);
            }
            if (array) std::printf("%s\n", io::json_text(all, 1).c_str());
            return status;
          }};
}

}  // namespace cvrsplat::cli
