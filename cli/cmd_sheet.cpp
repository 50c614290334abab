// `cvrsplat sheet FILE... -o OUTDIR [options]`: one sprite sheet (PNG +
// JSON) per input, rows = facings, columns = frames, on all cores
// (docs/sheets.md). The work is sheet::SheetJob over sheet::run_batch; this
// file only turns arguments into jobs.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.h"
#include "cli/console.h"
#include "cli/rows_columns.h"
#include "cli/view_options.h"
#include "core/file_read.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "io/png_io.h"
#include "sheet/batch.h"
#include "sheet/recipe.h"
#include "sheet/sheet_job.h"
#include "sheet/sheet_meta.h"

namespace cvrsplat::cli {
namespace {

namespace fs = std::filesystem;

// SIGINT/SIGTERM: let the writes in flight finish (each file appears whole or
// not at all) and start nothing new.
std::atomic<bool> g_cancel{false};
extern "C" void on_signal(int) { g_cancel.store(true); }

struct SheetArgs {
  std::vector<std::string> inputs, parts, recipes;
  std::string out_dir, name, facings = "all", frames = "all", depfile;
  ViewArgs view;
  BatchArgs batch;
  sheet::SheetJobOptions job;
  int shadow_alpha = 60;
  bool html = false, recursive = false;
};

bool has_ext(const fs::path& p, const char* want) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == want;
}

// Files as given; folders expand to their .cvr files (any case), sorted;
// with RECURSIVE those of every folder below too.
std::vector<std::string> expand(const std::vector<std::string>& inputs, bool recursive,
                                std::vector<std::string>& empty_dirs) {
  std::vector<std::string> out;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (!fs::is_directory(in, ec)) {
      out.push_back(in);
      continue;
    }
    std::vector<std::string> found;
    auto take = [&](const fs::directory_entry& e) {
      if (e.is_regular_file(ec) && has_ext(e.path(), ".cvr")) found.push_back(e.path().string());
    };
    if (recursive)
      for (const auto& e : fs::recursive_directory_iterator(in, fs::directory_options::skip_permission_denied, ec))
        take(e);
    else
      for (const auto& e : fs::directory_iterator(in, ec)) take(e);
    std::sort(found.begin(), found.end());
    if (found.empty()) empty_dirs.push_back(in);
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

// A Make-style rule "OUTPUTS: INPUTS" (the form CMake's DEPFILE and Ninja
// read): spaces and '#' escaped with a backslash, '$' doubled.
std::string make_path(const std::string& p) {
  std::string out;
  for (char c : p) {
    if (c == ' ' || c == '#') out += '\\';
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

// --depfile: every file the inputs read (models, animation files, recipes)
// as prerequisites of every file the sheets write, so a build system reruns
// the command when any of them changes (cvrsplat_add_sheets).
std::string depfile_text(const std::vector<sheet::SheetInput>& inputs, const SheetArgs& a) {
  std::set<std::string> deps;
  std::string rule;
  for (const sheet::SheetInput& in : inputs) {
    if (!in.recipe.empty()) deps.insert(fs::absolute(in.recipe).lexically_normal().string());
    for (const sheet::PartInput& p : in.parts)
      for (const std::string* f : {&p.file, &p.anim})
        if (!f->empty() && !core::is_stdin_path(*f)) deps.insert(fs::absolute(*f).lexically_normal().string());
    for (const std::string& out : sheet::sheet_file_names(a.job.spec, in.name))
      rule += make_path((fs::absolute(a.out_dir) / out).lexically_normal().string()) + " ";
  }
  if (rule.empty()) return {};
  rule.back() = ':';
  for (const std::string& d : deps) rule += " " + make_path(d);
  return rule + "\n";
}

int run_sheet(SheetArgs& a) {
  if (!finish_view_options(a.view, "sheet")) return 2;
  sheet::SheetSpec& spec = a.job.spec;
  spec.view = a.view.spec;
  spec.shadow_alpha = uint8_t(a.shadow_alpha);
  if (!parse_facings(a.facings, spec.facings)) {
    std::fprintf(stderr, "sheet: --facings takes all or a list of distinct 0..7, e.g. 0,2,4\n");
    return 2;
  }
  if (!parse_frames(a.frames, spec.first_frame, spec.last_frame)) {
    std::fprintf(stderr, "sheet: --frames takes all, N or A-B with A <= B\n");
    return 2;
  }
  if (a.inputs.empty() && a.parts.empty() && a.recipes.empty()) {
    std::fprintf(stderr, "sheet: nothing to do: give FILEs or folders, --part or --recipe\n");
    return 2;
  }
  // --name names the --part assembly, else the sheet of standard input.
  const bool stdin_input = std::find(a.inputs.begin(), a.inputs.end(), "-") != a.inputs.end();
  if (!a.name.empty() && a.parts.empty() && !stdin_input) {
    std::fprintf(stderr, "sheet: --name names the --part assembly or the sheet of - (standard input); give one\n");
    return 2;
  }
  if (!folder_output_ok("sheet", a.out_dir)) return 2;
  a.job.out_dir = a.out_dir;
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (!fs::is_directory(a.out_dir)) {
    std::fprintf(stderr, "sheet: cannot create the output folder %s: %s\n", core::printable(a.out_dir).c_str(),
                 ec ? ec.message().c_str() : "a file of that name exists");
    return 1;
  }

  std::vector<sheet::SheetInput> inputs;
  std::vector<std::string> refusals;
  std::vector<std::string> empty_dirs;
  for (const std::string& f : expand(a.inputs, a.recursive, empty_dirs)) {
    inputs.push_back(sheet::file_input(f, a.view.anim));
    if (f == "-" && !a.name.empty() && a.parts.empty()) inputs.back().name = core::valid_utf8(a.name);
    if (has_ext(f, ".vox")) {  // a MagicaVoxel model: a sheet is drawn from its .cvr
      refusals.resize(inputs.size());
      refusals.back() = "a MagicaVoxel model; make a .cvr of it first: cvrsplat convert " + f + " " +
                        (fs::path(f).replace_extension(".cvr")).string();
    }
  }
  for (const std::string& r : a.recipes) {
    auto in = sheet::read_recipe(r);
    if (!in) {
      sheet::SheetInput bad;
      bad.label = r;
      inputs.push_back(bad);
      refusals.resize(inputs.size());
      refusals.back() = in.error().to_string();
      continue;
    }
    inputs.push_back(std::move(*in));
  }
  if (!a.parts.empty()) {
    sheet::SheetInput assembly;
    for (const std::string& p : a.parts) {
      auto part = sheet::parse_part(p);
      if (!part) {
        std::fprintf(stderr, "sheet: %s\n", part.error().to_string().c_str());
        return 2;
      }
      assembly.parts.push_back(std::move(*part));
      assembly.label += (assembly.label.empty() ? "--part " : " --part ") + p;
    }
    // Valid UTF-8 like every sheet name (sheet/recipe.cpp): files and JSON agree.
    assembly.name = core::valid_utf8(a.name.empty() ? fs::path(assembly.parts[0].file).stem().string() : a.name);
    inputs.push_back(std::move(assembly));
  }
  refusals.resize(inputs.size());
  const std::string depfile = a.depfile.empty() ? std::string() : depfile_text(inputs, a);

  // Two inputs with the same name would write the same files: the later one is refused.
  std::map<std::string, std::string> names;
  std::vector<std::unique_ptr<sheet::BatchJob>> jobs;
  for (size_t i = 0; i < inputs.size(); ++i) {
    std::string refuse = refusals[i];
    if (refuse.empty()) {
      auto [it, fresh] = names.emplace(inputs[i].name, inputs[i].label);
      if (!fresh)
        refuse = "its sheet name '" + inputs[i].name + "' is already written by " + it->second;
    }
    jobs.push_back(sheet::make_sheet_job(std::move(inputs[i]), a.job, refuse));
  }
  for (const std::string& d : empty_dirs) std::fprintf(stderr, "sheet: no .cvr files in %s\n", core::printable(d).c_str());

  sheet::BatchOptions bo = batch_options(a.batch, "sheet");
  bo.cancel = &g_cancel;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const sheet::BatchReport report = sheet::run_batch(jobs, bo);
  print_stats(a.batch, report, "sheet");
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (report.ok > 0) note("sheet: wrote to %s\n", core::printable(a.out_dir).c_str());
  if (a.html && report.ok > 0 && write_gallery_page("sheet", a.out_dir) != 0) return 1;
  if (report.exit_code() != 0) return report.exit_code();
  if (!a.depfile.empty()) {
    const auto* bytes = reinterpret_cast<const uint8_t*>(depfile.data());
    if (auto st = io::write_file_atomic(a.depfile, {bytes, depfile.size()}); !st) {
      std::fprintf(stderr, "sheet: %s\n", st.error().to_string().c_str());
      return 1;
    }
  }
  return empty_dirs.empty() ? 0 : 1;
}

}  // namespace

Command add_sheet(CLI::App& root) {
  auto a = std::make_shared<SheetArgs>();
  CLI::App* app = root.add_subcommand("sheet", "Sprite sheets (PNG + JSON) of .cvr models, on all cores");
  app->add_option("FILE", a->inputs, ".cvr files and folders (their .cvr files, any case); - reads standard input");
  app->add_flag("-r,--recursive", a->recursive, "folders: also the .cvr files of every folder below");
  app->add_option("-o,--output", a->out_dir, "output folder (created if missing)")->required();
  app->add_option("--facings", a->facings, "rows: all, or a list such as 0,2,4")->capture_default_str();
  app->add_option("--frames", a->frames, "columns: all, N, or A-B")->capture_default_str();
  add_view_options(*app, a->view);
  app->add_flag("--indexed", a->job.spec.indexed, "also NAME_indexed.png: 8-bit, the model's palette");
  app->add_flag("--allow-empty", a->job.spec.allow_empty, "write sheets with nothing drawn (else the job fails)");
  const std::map<std::string, sheet::MetaFormat> metas = {{"hash", sheet::MetaFormat::hash},
                                                           {"array", sheet::MetaFormat::array},
                                                           {"aseprite", sheet::MetaFormat::aseprite}};
  app->add_option("--meta", a->job.format,
                  "hash (TexturePacker JSON Hash) | array (JSON Array) | aseprite (frames named 0..N-1 with "
                  "durations, for Phaser's load.aseprite)")
      ->transform(CLI::CheckedTransformer(metas, CLI::ignore_case));
  const std::map<std::string, sheet::SheetLayout> layouts = {{"grid", sheet::SheetLayout::grid},
                                                              {"packed", sheet::SheetLayout::packed}};
  app->add_option("--layout", a->job.spec.layout, "grid (equal cells) | packed (trimmed, stb_rect_pack)")
      ->transform(CLI::CheckedTransformer(layouts, CLI::ignore_case));
  app->add_option("--padding", a->job.spec.padding, "transparent pixels between and around cells")
      ->capture_default_str()->check(CLI::Range(0, 64));
  add_shadow_options(*app, a->job.spec.shadow, a->job.spec.composite);
  app->add_option("--shadow-alpha", a->shadow_alpha, "alpha of shadow pixels (black)")
      ->capture_default_str()->check(CLI::Range(1, 255));
  app->add_option("--part", a->parts, "FILE[,anim=FILE][,offset=x:y:z][,frame=N]: one part of an assembly");
  app->add_option("--name", a->name,
                  "sheet name of the --part assembly (default: the first part), or of - (default: stdin)");
  app->add_option("--recipe", a->recipes, "unit.json listing the parts (docs/sheets.md)");
  add_batch_options(*app, a->batch, "file");
  app->add_option("--depfile", a->depfile, "also write a Make-style depfile: the outputs and every file read");
  add_max_size_option(*app, a->job.spec.max_size);
  app->add_flag("--html", a->html, "also OUTDIR/index.html, the gallery of every sheet in OUTDIR");
  app->add_option("--png-level", a->job.png_level,
                  "PNG compression 0..12: 0 stored, 1 fastest .. 12 smallest (libdeflate's levels)")
      ->capture_default_str()->check(CLI::Range(0, io::kPngMaxLevel));
  app->add_flag("--png-rgba", a->job.spec.png_rgba,
                "write the RGBA layers as truecolour PNGs (colour type 6); by default those a palette holds are 8-bit palette PNGs with the same pixels");
  return Command{app, [a] { return run_sheet(*a); }};
}

}  // namespace cvrsplat::cli
