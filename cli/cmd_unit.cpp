// `cvrsplat unit --chassis … --weapon … --armour … --reactor … --smac DIR -o OUTDIR`:
// one unit the way the game's vehicle builder assembles it (engine-details §5,
// render/units), drawn at each facing as an 8-bit PNG with the game palette
// (NAME_f<k>.png) plus NAME.json with the parts list. Component names are
// alpha.txt's, case-insensitive, full or short ("speeder", "chaos_gun",
// "synthmetal", "fusion"); an unknown name lists the valid ones.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "render/atomic_file.h"
#include "render/png_io.h"
#include "render/render.h"
#include "render/units/unit_catalogue.h"
#include "render/units/unit_json.h"
#include "render/units/unit_scene.h"

namespace cvrsplat::cli {
namespace {

struct UnitArgs {
  std::string smac, out, chassis, weapon, armour, reactor = "Fission", native;
  std::vector<std::string> abilities;
  std::vector<int> facings{0, 1, 2, 3, 4, 5, 6, 7};
  int faction = 1, counter = 0, zoom = 0;
  bool fit = false;
};

int fail(const std::string& what) {
  std::fprintf(stderr, "unit: %s\n", what.c_str());
  return 1;
}

// The spec from the names, or a usage message (exit 2).
core::Result<render::UnitSpec> parse_spec(const render::Components& comp, const UnitArgs& a) {
  render::UnitSpec s;
  s.faction = a.faction, s.counter = a.counter;
  if (!a.native.empty()) {
    const std::string n = render::normalise_name(a.native);
    s.native = n == "worms" || n == "mind worms" ? render::kNativeMindWorms
               : n == "isle" || n == "isle of the deep" ? render::kNativeIsle
               : n == "locusts" || n == "locusts of chiron" ? render::kNativeLocusts
                                                            : 0;
    if (!s.native) return core::Error{{}, {}, 0, "--native takes worms, isle or locusts"};
    return s;
  }
  if (a.chassis.empty() || a.weapon.empty() || a.armour.empty())
    return core::Error{{}, {}, 0, "--chassis, --weapon and --armour are required (or --native)"};
  auto c = comp.find_chassis(a.chassis);
  if (!c) return c.error();
  auto w = comp.find_weapon(a.weapon);
  if (!w) return w.error();
  auto ar = comp.find_armour(a.armour);
  if (!ar) return ar.error();
  auto r = comp.find_reactor(a.reactor);
  if (!r) return r.error();
  s.chassis = c.value(), s.weapon = w.value(), s.armour = ar.value(), s.reactor = r.value();
  for (const auto& name : a.abilities) {
    auto ab = comp.find_ability(name);
    if (!ab) return ab.error();
    s.abilities |= 1u << ab.value();
  }
  return s;
}

int run_unit(const UnitArgs& a) {
  if (a.faction < 0 || a.faction > 7) {
    std::fprintf(stderr, "unit: --faction takes a slot 0..7\n");
    return 2;
  }
  if (a.counter < 0 || a.zoom < -15) {
    std::fprintf(stderr, "unit: --counter must be >= 0 and --zoom >= -15\n");
    return 2;
  }
  auto data = render::load_unit_data(a.smac);
  if (!data) return fail(data.error().to_string());
  for (const auto& w : data->warnings) std::fprintf(stderr, "unit: warning: %s\n", w.c_str());
  auto spec = parse_spec(data->components, a);
  if (!spec) {
    std::fprintf(stderr, "unit: %s\n", spec.error().message.c_str());
    return 2;
  }
  auto unit = render::build_unit(data->components, spec.value(), data->offsets);
  if (!unit) return fail(unit.error().to_string());
  if (!unit->spec.native)
    if (auto ok = render::design_allowed(data->components, unit->spec); !ok)
      std::fprintf(stderr, "unit: warning: %s: the game does not allow this design: %s\n", unit->name.c_str(),
                   ok.error().message.c_str());
  render::ModelCache cache;
  auto scene = render::unit_scene(data.value(), unit.value(), cache);
  if (!scene) return fail(scene.error().to_string());

  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) return fail(a.out + ": cannot create the folder: " + ec.message());
  std::vector<std::string> images;
  render::PreparedView scratch;
  render::Frame frame, overlay;
  for (int facing : a.facings) {
    render::ViewSpec v = unit->view(a.zoom);
    v.facing = facing, v.fit = a.fit;
    render::render_view(scene->scene, v, scratch, frame, render::kOutIndex);
    if (!scene->overlay.parts.empty()) {  // Probability Sheath: the second pass (engine-details §3.4)
      v.canvas = frame.canvas;
      render::render_view(scene->overlay, v, scratch, overlay, render::kOutIndex);
      render::compose_sheath(frame, overlay, data->colours.sheath);
    }
    const std::string file = unit->name + "_f" + std::to_string(facing) + ".png";
    if (auto st = render::write_indexed_png(a.out + "/" + file, frame.index, &frame.coverage, data->palette.rgb);
        !st)
      return fail(st.error().to_string());
    images.push_back(file);
  }
  const std::string slot = data->slot_names[static_cast<size_t>(unit->spec.faction)];
  const std::string json = render::unit_json(data->components, unit.value(), slot, images);
  const std::string json_path = a.out + "/" + unit->name + ".json";
  if (auto st = render::write_file_atomic(json_path, {reinterpret_cast<const uint8_t*>(json.data()), json.size()});
      !st)
    return fail(st.error().to_string());
  std::printf("%s: %zu parts, %zu images in %s\n", unit->name.c_str(), unit->parts.size(), images.size(),
              a.out.c_str());
  return 0;
}

}  // namespace

Command add_unit(CLI::App& root) {
  auto a = std::make_shared<UnitArgs>();
  CLI::App* app = root.add_subcommand(
      "unit", "Build one unit from its parts as the game's vehicle builder does and draw each facing");
  app->add_option("--smac", a->smac, "game folder: the .cvr files, alpha.txt, palette.pcx, system.txt (any case)")
      ->required();
  app->add_option("-o,--output", a->out, "output folder (NAME_f<k>.png per facing and NAME.json)")->required();
  app->add_option("--chassis", a->chassis,
                  "alpha.txt #CHASSIS: Infantry, Speeder, Hovertank, Foil, Cruiser, Needlejet, Copter, Gravship, "
                  "Missile");
  app->add_option("--weapon", a->weapon,
                  "alpha.txt #WEAPONS, full or short name: Hand Weapons, Laser, Particle Impactor, Gatling Laser, "
                  "Missile Launcher, Chaos Gun, Fusion Laser, Tachyon Bolt, Plasma Shard, Quantum Laser, Graviton "
                  "Gun, Singularity Laser, Psi Attack, Planet Buster, Colony Module, Terraforming Unit, Troop "
                  "Transport, Supply Transport, Probe Team, Alien Artifact, Conventional Payload");
  app->add_option("--armour,--armor", a->armour,
                  "alpha.txt #DEFENSES, full or short name: No Armor (Scout), Synthmetal, Plasma (Steel), "
                  "Silksteel, Photon (Wall), Probability (Sheath), Neutronium, Antimatter, Stasis, Psi");
  app->add_option("--reactor", a->reactor, "alpha.txt #REACTORS: Fission, Fusion, Quantum, Singularity")
      ->capture_default_str();
  app->add_option("--ability", a->abilities,
                  "alpha.txt #ABILITIES (repeatable); with models: Super Former, Air Superiority, Carrier Deck, "
                  "Comm Jammer, Antigrav Struts, Fungicide Tanks, Heavy Artillery, Hypnotic Trance, Repair Bay, "
                  "Drop Pods");
  app->add_option("--native", a->native, "a native instead of a design: worms, isle, locusts");
  app->add_option("--faction", a->faction,
                  "faction slot 0..7 (the player number; system.txt: 0 alien, 1 Gaian green, 2 Labyrinth blue, "
                  "3 Archon white, 4 Morgan yellow, 5 Spartan black, 6 Conclavist orange, 7 Keeper purple)")
      ->capture_default_str();
  app->add_option("--counter", a->counter, "the game's animation counter (frames of the animated parts)")
      ->capture_default_str();
  app->add_option("--zoom", a->zoom, "zoom: scale 0.07*(zoom+16)/16, cell 100x75 scaled alike")->capture_default_str();
  app->add_option("--facings", a->facings, "facings to draw (0..7)")->delimiter(',');
  app->add_flag("--fit", a->fit, "grow the canvas to the unit's extent over all facings");
  return Command{app, [a] { return run_unit(*a); }};
}

}  // namespace cvrsplat::cli
