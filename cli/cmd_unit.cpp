// `cvrsplat unit` and `cvrsplat units`: the game's units, built from their
// parts as its vehicle builder does (engine-details §5, render/units), as
// sprite sheets (sheet/sheet.h) named after the unit, with NAME.unit.json
// listing the parts. `unit` draws one design (or a native); `--views` writes
// instead one 8-bit PNG per facing at the game's cell (NAME_f<k>.png), the
// images the game itself draws. `units` draws every design the game allows
// (units/unit_catalogue.h), or the filtered subset, on all cores, a
// failing unit never stopping the others, plus index.json listing every
// sheet. Component names are alpha.txt's, case-insensitive, full or short.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/console.h"
#include "cli/rows_columns.h"
#include "cli/view_options.h"
#include "core/text.h"
#include "io/json_text.h"
#include "io/atomic_file.h"
#include "io/png_io.h"
#include "render/render.h"
#include "units/unit_catalogue.h"
#include "units/unit_json.h"
#include "units/unit_scene.h"
#include "units/unit_sheet_job.h"

namespace cvrsplat::cli {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_unit_cancel{false};
extern "C" void on_unit_signal(int) { g_unit_cancel.store(true); }

// Options both commands share.
struct UnitCommon {
  std::string smac, out;
  int faction = 1, counter = 0, shadow_alpha = 60;
  std::string facings = "all", frames = "all";
  bool animate = false, indexed = false, shadow = false, composite = false, html = false, allow_empty = false,
       png_rgba = false;
  int padding = 1, png_level = io::kPngFastLevel, max_size = render::kDefaultMaxSize;
  std::string layout = "grid", meta = "hash";
  ViewArgs view;
  BatchArgs batch;
};

struct UnitArgs {
  UnitCommon c;
  std::string chassis, weapon, armour, reactor, native;  // no armour / reactor: No Armor, the first
  std::vector<std::string> abilities;
  bool views = false;
};

struct UnitsArgs {
  UnitCommon c;
  std::vector<std::string> chassis, weapons, armours, reactors, abilities;
  bool natives = false, list = false;
};

int fail(const char* cmd, const std::string& what, int code = 1) {
  std::fprintf(stderr, "%s: %s\n", cmd, what.c_str());
  return code;
}

// The common options' checks beyond CLI11's (facings and frames are checked
// by sheet_options: parse_facings refuses a facing twice).
bool finish_common(UnitCommon& c, const char* cmd) {
  return folder_output_ok(cmd, c.out) && finish_view_options(c.view, cmd);
}

void add_common(CLI::App& app, UnitCommon& c) {
  app.add_option("--smac", c.smac, "game folder: the .cvr files, alpha.txt, palette.pcx, system.txt (any case)")
      ->required();
  app.add_option("-o,--output", c.out, "output folder (created if missing); required but with --list");
  app.add_option("--faction", c.faction,
                 "faction slot 0..7, the player number (system.txt: 0 alien red, 1 Gaian green, 2 Labyrinth "
                 "blue, 3 Archon white, 4 Morgan yellow, 5 Spartan black, 6 Conclavist orange, 7 Keeper purple)")
      ->capture_default_str()->check(CLI::Range(0, 7));
  app.add_option("--counter", c.counter, "the game's animation counter (frame of the animated parts)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--facings", c.facings, "sheet rows / views: all, or facings 0..7 such as 0,2,4")
      ->capture_default_str();
  app.add_option("--frames", c.frames, "sheet columns: all, N, or A-B (with --animate: counters)")
      ->capture_default_str();
  app.add_option("--shadow-alpha", c.shadow_alpha, "alpha of shadow pixels (black)")
      ->capture_default_str()->check(CLI::Range(1, 255));
  app.add_flag("--animate", c.animate, "columns = counters 0..N-1 (the animated parts' frames)");
  add_view_options(app, c.view);
  app.add_flag("--indexed", c.indexed, "also NAME_indexed.png: 8-bit, the game palette");
  app.add_flag("--allow-empty", c.allow_empty, "write sheets with nothing drawn (else the job fails)");
  add_shadow_options(app, c.shadow, c.composite);
  app.add_option("--layout", c.layout, "grid | packed")->check(CLI::IsMember({"grid", "packed"}, CLI::ignore_case));
  app.add_option("--meta", c.meta, "hash | array | aseprite (TexturePacker JSON Hash / Array, Aseprite's array)")
      ->check(CLI::IsMember({"hash", "array", "aseprite"}, CLI::ignore_case));
  app.add_option("--padding", c.padding, "transparent pixels between and around cells")->check(CLI::Range(0, 64));
  app.add_option("--png-level", c.png_level,
                 "PNG compression 0..12: 0 stored, 1 fastest .. 12 smallest (libdeflate's levels)")
      ->capture_default_str()->check(CLI::Range(0, io::kPngMaxLevel));
  app.add_flag("--png-rgba", c.png_rgba, "write the RGBA layers as truecolour PNGs (colour type 6); by default those a palette holds are 8-bit palette PNGs with the same pixels");
  add_batch_options(app, c.batch, "sheet");
  add_max_size_option(app, c.max_size);
  app.add_flag("--html", c.html, "also OUTDIR/index.html, the gallery of every sheet in OUTDIR");
}

// The batch's exit code, after the gallery when --html asked for it.
int with_gallery(const char* cmd, const UnitCommon& c, const sheet::BatchReport& report) {
  if (c.html && report.ok > 0 && write_gallery_page(cmd, c.out) != 0) return 1;
  return report.exit_code();
}

// The sheet options, or false after saying which option is wrong.
bool sheet_options(const char* cmd, const UnitCommon& c, sheet::SheetJobOptions& o) {
  o.spec.view = c.view.spec;
  if (!parse_facings(c.facings, o.spec.facings)) {
    std::fprintf(stderr, "%s: --facings takes all or a list of distinct 0..7, e.g. 0,2,4\n", cmd);
    return false;
  }
  if (!parse_frames(c.frames, o.spec.first_frame, o.spec.last_frame)) {
    std::fprintf(stderr, "%s: --frames takes all, N or A-B with A <= B\n", cmd);
    return false;
  }
  o.spec.shadow_alpha = uint8_t(c.shadow_alpha);
  o.spec.indexed = c.indexed, o.spec.shadow = c.shadow, o.spec.composite = c.composite;
  o.spec.padding = c.padding;
  o.spec.max_size = c.max_size;
  o.spec.allow_empty = c.allow_empty;
  o.spec.layout = c.layout == "packed" ? sheet::SheetLayout::packed : sheet::SheetLayout::grid;
  o.format = c.meta == "array"      ? sheet::MetaFormat::array
             : c.meta == "aseprite" ? sheet::MetaFormat::aseprite
                                    : sheet::MetaFormat::hash;
  o.out_dir = c.out;
  o.png_level = c.png_level;
  o.spec.png_rgba = c.png_rgba;
  return true;
}

// Loads the folder's unit data and makes the output folder (unless only
// LISTING). Without --light the units are lit as that folder's game lights
// them (its system.txt).
core::Result<units::UnitData> prepare(const char* cmd, UnitCommon& c, bool listing = false) {
  if (c.out.empty() && !listing)
    return core::make_error(core::ErrorKind::usage, "-o/--output OUTDIR is required");
  auto data = units::load_unit_data(c.smac);
  if (!data) return data.error();
  for (const auto& w : data->warnings) note("%s: warning: %s\n", cmd, core::printable(w).c_str());
  if (!light_given(c.view)) {
    std::string note;
    auto light = units::system_light(data.value(), note);
    if (!light) return light.error();
    if (!note.empty()) cli::note("%s: note: %s\n", cmd, note.c_str());
    c.view.spec.light = light.value();
  }
  if (listing) return data;
  std::error_code ec;
  fs::create_directories(c.out, ec);
  if (!fs::is_directory(c.out))
    return core::make_error(core::ErrorKind::io, c.out,
                            "cannot create the output folder: " +
                                (ec ? ec.message() : std::string("a file of that name exists")));
  return data;
}

sheet::BatchReport run_jobs(std::vector<std::unique_ptr<sheet::BatchJob>>& jobs, const UnitCommon& c,
                             const char* what) {
  sheet::BatchOptions bo = batch_options(c.batch, what);
  bo.what = what;
  bo.cancel = &g_unit_cancel;
  std::signal(SIGINT, on_unit_signal);
  std::signal(SIGTERM, on_unit_signal);
  sheet::BatchReport r = sheet::run_batch(jobs, bo);
  print_stats(c.batch, r, what);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return r;
}

// ---- unit ----

core::Result<units::UnitSpec> parse_spec(const units::Components& comp, const UnitArgs& a) {
  units::UnitSpec s;
  s.faction = a.c.faction, s.counter = a.c.counter;
  if (!a.native.empty()) {
    const std::string n = units::normalise_name(a.native);
    s.native = n == "worms" || n == "mind worms"                 ? units::kNativeMindWorms
               : n == "isle" || n == "isle of the deep"          ? units::kNativeIsle
               : n == "locusts" || n == "locusts of chiron"      ? units::kNativeLocusts
                                                                 : 0;
    if (!s.native) return core::make_error(core::ErrorKind::usage, "--native takes worms, isle or locusts");
    return s;
  }
  if (a.chassis.empty() || a.weapon.empty())
    return core::make_error(core::ErrorKind::usage, "--chassis and --weapon are required (or --native)");
  auto c = comp.find_chassis(a.chassis);
  if (!c) return c.error();
  auto w = comp.find_weapon(a.weapon);
  if (!w) return w.error();
  // No --armour, or "none": #DEFENSES row 0, No Armor; no --reactor: #REACTORS row 0 (id 1).
  const bool no_armour = a.armour.empty() || units::normalise_name(a.armour) == "none";
  auto ar = no_armour ? core::Result<int>(0) : comp.find_armour(a.armour);
  if (!ar) return ar.error();
  auto r = a.reactor.empty() ? core::Result<int>(1) : comp.find_reactor(a.reactor);
  if (!r) return r.error();
  s.chassis = c.value(), s.weapon = w.value(), s.armour = ar.value(), s.reactor = r.value();
  for (const auto& name : a.abilities) {
    auto ab = comp.find_ability(name);
    if (!ab) return ab.error();
    s.abilities |= 1u << ab.value();
  }
  return s;
}

// --views: one PNG per facing at the game's cell, as the game draws it.
int write_views(const units::UnitData& data, const units::Unit& unit, const UnitCommon& c) {
  units::ModelCache cache;
  auto scene = units::unit_scene(data, unit, cache);
  if (!scene) return fail("unit", scene.error().to_string());
  std::vector<std::string> images;
  render::PreparedView scratch;
  render::Frame frame, overlay;
  sheet::SheetJobOptions opt;
  if (!sheet_options("unit", c, opt)) return 2;
  for (int facing : opt.spec.facings) {
    render::ViewSpec v = c.view.spec;
    v.facing = facing, v.scale_num = unit.scale_num, v.scale_den = unit.scale_den;
    render::render_view(scene->scene, v, scratch, frame, render::kOutIndex);
    if (!scene->overlay.parts.empty()) {  // Probability Sheath: the second pass (engine-details §3.4)
      v.canvas = frame.canvas;
      render::render_view(scene->overlay, v, scratch, overlay, render::kOutIndex);
      units::compose_sheath(frame, overlay, data.colours.sheath);
    }
    const std::string file = unit.name + "_f" + std::to_string(facing) + ".png";
    if (auto st = io::write_indexed_png(c.out + "/" + file, frame.index, &frame.coverage, data.palette.rgb); !st)
      return fail("unit", st.error().to_string());
    images.push_back(file);
  }
  const std::string json = units::unit_json(data.components, unit,
                                             data.slot_names[static_cast<size_t>(unit.spec.faction)], images);
  const std::string path = c.out + "/" + unit.name + ".unit.json";
  if (auto st = io::write_file_atomic(path, {reinterpret_cast<const uint8_t*>(json.data()), json.size()}); !st)
    return fail("unit", st.error().to_string());
  summary("%s: %zu parts, %zu views in %s\n", unit.name.c_str(), unit.parts.size(), images.size(), c.out.c_str());
  return 0;
}

int run_unit(UnitArgs& a) {
  if (!finish_common(a.c, "unit")) return 2;
  auto data = prepare("unit", a.c);
  if (!data) return fail("unit", data.error().to_string());
  auto spec = parse_spec(data->components, a);
  if (!spec) return fail("unit", spec.error().message, 2);
  auto unit = units::build_unit(data->components, spec.value(), data->offsets);
  if (!unit) return fail("unit", unit.error().to_string());
  if (!unit->spec.native)
    if (auto ok = units::design_allowed(data->components, unit->spec); !ok)
      note("unit: warning: %s: the game does not allow this design: %s\n", unit->name.c_str(),
           ok.error().message.c_str());
  if (!unit->overlay.empty() && !a.views)
    note("unit: warning: the Probability Sheath overlay is drawn only with --views\n");
  if (a.views) return write_views(data.value(), unit.value(), a.c);
  sheet::SheetJobOptions opt;
  if (!sheet_options("unit", a.c, opt)) return 2;
  std::vector<std::unique_ptr<sheet::BatchJob>> jobs;
  jobs.push_back(units::make_unit_sheet_job(data.value(), std::make_shared<units::ModelCache>(), spec.value(),
                                             opt, a.c.animate));
  return with_gallery("unit", a.c, run_jobs(jobs, a.c, "unit"));
}

// ---- units ----

template <class Find>
core::Result<std::vector<int>> ids_of(const std::vector<std::string>& names, Find find) {
  std::vector<int> out;
  for (const auto& n : names) {
    auto id = find(n);
    if (!id) return id.error();
    out.push_back(id.value());
  }
  return out;
}

int run_units(UnitsArgs& a) {
  if (!finish_common(a.c, "units")) return 2;
  auto data = prepare("units", a.c, a.list);
  if (!data) return fail("units", data.error().to_string());
  const units::Components& comp = data->components;
  units::CatalogueFilter f;
  f.faction = a.c.faction, f.counter = a.c.counter, f.natives = a.natives;
  auto ch = ids_of(a.chassis, [&](const std::string& n) { return comp.find_chassis(n); });
  auto we = ids_of(a.weapons, [&](const std::string& n) { return comp.find_weapon(n); });
  auto ar = ids_of(a.armours, [&](const std::string& n) { return comp.find_armour(n); });
  auto re = ids_of(a.reactors, [&](const std::string& n) { return comp.find_reactor(n); });
  for (const auto* r : {&ch, &we, &ar, &re})
    if (!*r) return fail("units", r->error().message, 2);
  f.chassis = ch.value(), f.weapons = we.value(), f.armours = ar.value(), f.reactors = re.value();
  auto ab = ids_of(a.abilities, [&](const std::string& n) { return comp.find_ability(n); });
  if (!ab) return fail("units", ab.error().message, 2);
  // --ability: the designs that can carry every named ability, carrying them.
  std::vector<units::UnitSpec> specs;
  for (units::UnitSpec s : units::unit_catalogue(comp, f)) {
    if (!s.native)
      for (int row : ab.value()) s.abilities |= 1u << row;
    if (s.native ? ab->empty() : units::design_allowed(comp, s).ok()) specs.push_back(s);
  }
  if (specs.empty()) return fail("units", "no design the game allows matches the filter", 2);
  if (a.list) {  // --list / --dry-run: the names, nothing drawn or written
    for (const auto& s : specs) std::printf("%s\n", units::unit_name(comp, s).c_str());
    note("units: %zu designs\n", specs.size());
    return 0;
  }

  auto cache = std::make_shared<units::ModelCache>();
  sheet::SheetJobOptions opt;
  if (!sheet_options("units", a.c, opt)) return 2;
  std::vector<std::unique_ptr<sheet::BatchJob>> jobs;
  for (const auto& s : specs) jobs.push_back(units::make_unit_sheet_job(data.value(), cache, s, opt, a.c.animate));
  const sheet::BatchReport report = run_jobs(jobs, a.c, "units");

  // index.json: every unit with its files, or why it failed (job order = catalogue order).
  nlohmann::ordered_json index;
  index["smac"] = a.c.smac;
  index["faction_slot"] = a.c.faction;
  index["counter"] = a.c.counter;
  nlohmann::ordered_json units = nlohmann::ordered_json::array();
  for (size_t i = 0; i < specs.size(); ++i) {
    nlohmann::ordered_json u;
    u["name"] = units::unit_name(comp, specs[i]);
    u["ids"] = {specs[i].chassis, specs[i].weapon, specs[i].armour, specs[i].reactor};
    if (specs[i].native) u["native"] = specs[i].native;
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    if (i < report.written.size())
      for (const auto& p : report.written[i]) files.push_back(fs::path(p).filename().string());
    u["files"] = files;
    for (const auto& fl : report.failures)
      if (fl.label == u["name"])
        u["error"] = fl.message, u["error_kind"] = fl.kind, u["error_stage"] = fl.stage;
    units.push_back(std::move(u));
  }
  index["units"] = std::move(units);
  index["ok"] = report.ok;
  index["failed"] = report.failed;
  const std::string json = io::json_text(index, 1) + "\n";
  if (auto st = io::write_file_atomic(a.c.out + "/index.json",
                                          {reinterpret_cast<const uint8_t*>(json.data()), json.size()});
      !st)
    return fail("units", st.error().to_string());
  return with_gallery("units", a.c, report);
}

void add_design_help(CLI::App& app, std::string& chassis, std::string& weapon, std::string& armour,
                     std::string& reactor) {
  app.add_option("--chassis", chassis,
                 "alpha.txt #CHASSIS: Infantry, Speeder, Hovertank, Foil, Cruiser, Needlejet, Copter, Gravship, "
                 "Missile");
  app.add_option("--weapon", weapon,
                 "alpha.txt #WEAPONS, full or short name: Hand Weapons, Laser, Particle Impactor, Gatling Laser, "
                 "Missile Launcher, Chaos Gun, Fusion Laser, Tachyon Bolt, Plasma Shard, Quantum Laser, Graviton "
                 "Gun, Singularity Laser, Psi Attack, Planet Buster, Colony Module, Terraforming Unit, Troop "
                 "Transport, Supply Transport, Probe Team, Alien Artifact, Conventional Payload");
  app.add_option("--armour,--armor", armour,
                 "alpha.txt #DEFENSES, full or short name: No Armor (Scout), Synthmetal, Plasma Steel, Silksteel, "
                 "Photon Wall, Probability Sheath, Neutronium, Antimatter, Stasis, Psi; none or left out: No Armor");
  app.add_option("--reactor", reactor,
                 "alpha.txt #REACTORS: Fission, Fusion, Quantum, Singularity; left out: the first (Fission)");
}

}  // namespace

Command add_unit(CLI::App& root) {
  auto a = std::make_shared<UnitArgs>();
  CLI::App* app = root.add_subcommand(
      "unit", "One unit built from its parts as the game's vehicle builder does, as a sprite sheet");
  add_common(*app, a->c);
  add_design_help(*app, a->chassis, a->weapon, a->armour, a->reactor);
  app->add_option("--ability", a->abilities,
                  "alpha.txt #ABILITIES (repeatable); with models: Super Former, Air Superiority, Carrier Deck, "
                  "Comm Jammer, Antigrav Struts, Fungicide Tanks, Heavy Artillery, Hypnotic Trance, Repair Bay, "
                  "Drop Pods");
  app->add_option("--native", a->native, "a native instead of a design: worms, isle, locusts");
  app->add_flag("--views", a->views, "one 8-bit PNG per facing at the game's cell instead of a sheet");
  return Command{app, [a] { return run_unit(*a); }};
}

Command add_units(CLI::App& root) {
  auto a = std::make_shared<UnitsArgs>();
  CLI::App* app = root.add_subcommand(
      "units", "Every unit design the game allows (or a filtered subset) as sprite sheets, plus index.json");
  add_common(*app, a->c);
  app->add_option("--chassis", a->chassis, "only these chassis (names, comma-separated)")->delimiter(',');
  app->add_option("--weapon", a->weapons, "only these weapons / modules")->delimiter(',');
  app->add_option("--armour,--armor", a->armours, "only these armours")->delimiter(',');
  app->add_option("--reactor", a->reactors, "only these reactors")->delimiter(',');
  app->add_flag("--natives", a->natives, "also Mind Worms, Isle of the Deep, Locusts of Chiron");
  app->add_option("--ability", a->abilities, "only designs that can carry these abilities, drawn with them")
      ->delimiter(',');
  app->add_flag("--list,--dry-run", a->list, "print the names of the designs the filter selects; draw nothing");
  return Command{app, [a] { return run_units(*a); }};
}


}  // namespace cvrsplat::cli
