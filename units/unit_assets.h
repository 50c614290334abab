// cvrsplat::units — a game folder's unit data, and a unit's parts resolved
// to loaded models and colour tables, ready for the renderer's scene.
//
// load_unit_data reads (case-insensitively, units::GameDir) alpha.txt,
// palette.pcx, system.txt, VBP.cvr and the four animation files of the
// offsets, and builds the colour tables once. Missing alpha.txt, palette.pcx
// or VBP.cvr is an Error; a missing system.txt falls back to the exe's
// colours with a warning (engine-units §2.1) and the built-in light
// (system_light); a missing animation file is an
// Error only for a unit that needs its offset. resolve_parts loads each
// part's model through a ModelCache (thread-safe, each file decoded once) and
// returns an Error naming the unit and every missing file.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "units/game_dir.h"
#include "units/game_text.h"
#include "core/model.h"
#include "core/result.h"
#include "render/prepare_cache.h"
#include "units/colour_tables.h"
#include "units/components.h"
#include "units/drawn_sheets.h"
#include "units/unit_builder.h"

namespace cvrsplat::units {

struct UnitData {
  units::GameDir dir;
  Components components;
  GamePalette palette;
  ColourKeys keys;
  UnitColours colours;
  AnimOffsets offsets;
  std::array<std::string, 8> slot_names;        // system.txt's names of the faction slots
  std::vector<std::string> missing_anim_files;  // by PartOffset: "AVGMTGUN.cvr", ...
  std::vector<std::string> warnings;
  std::string system_txt;                       // its path, "" when the folder has none
  std::optional<LightDir> light_dir;         // its #VEH_LIGHT_DIR_MAP, nullopt when absent
};

core::Result<UnitData> load_unit_data(const std::string& folder);

// The shading light the folder's game uses (engine-details §7, "The shipped
// light"): system.txt's #VEH_LIGHT_DIR_MAP normalised in double, stored
// float32. A missing file or key keeps the exe's built-in vector and sets
// NOTE to one line saying so; 0, 0, 0 (NaN in the game) is an Error naming
// system.txt and the line.
core::Result<core::Vec3f> system_light(const UnitData& data, std::string& note);

// The animation file an offset comes from ("" for none and O_I).
const char* offset_source_file(PartOffset o);

class ModelCache {
 public:
  core::Result<std::shared_ptr<const core::Model>> get(const units::GameDir& dir, const std::string& file);
  // SHA-256 (hex) of the file at PATH, computed once.
  core::Result<std::string> sha256(const std::string& path);
  // Prepared objects of these models, shared by every sheet of the run: the
  // models are kept as long as the cache (render/prepare_cache.h).
  render::PrepareCache& prepared() { return prepared_; }
  // Sheets drawn so far, for designs that draw the same scene (drawn_sheets.h):
  // the jobs sharing this cache must share their sheet options too.
  DrawnSheets& drawn() { return drawn_; }

 private:
  std::mutex mu_;
  std::map<std::string, std::shared_ptr<const core::Model>> models_;  // by lower-case name
  std::map<std::string, std::string> hashes_;                          // by path
  render::PrepareCache prepared_;
  DrawnSheets drawn_;
};

struct ResolvedPart {
  UnitPart part;
  std::shared_ptr<const core::Model> model;
  int frame = 0;                          // part.frame % the model's frame count (engine-details §3.2)
  const render::ColourTable* table = nullptr;     // nullptr: the model's own shade table
};

// Every file the unit needs that the folder lacks (parts and offset sources).
std::vector<std::string> missing_files(const UnitData& data, const Unit& unit);

core::Result<std::vector<ResolvedPart>> resolve_parts(const UnitData& data, const Unit& unit,
                                                      const std::vector<UnitPart>& parts, ModelCache& cache);

}  // namespace cvrsplat::units
