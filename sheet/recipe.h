// cvrsplat::sheet — what one sheet is made of: a file, or a unit's parts.
//
// A SheetInput lists the .cvr parts of one scene (cvr-format §1.4,
// engine-details §5: a unit is several files drawn into one depth buffer,
// each with an optional animation file, an attachment offset added to its
// object locations and a fixed frame) and the name of the sheet.
//
// parse_part reads the `--part` syntax FILE[,anim=FILE][,offset=x:y:z][,frame=N].
// read_recipe reads a recipe file (docs/sheets.md gives the schema):
//   {"name": "rover",                     optional; default the file's stem
//    "parts": [{"file": "VB.cvr",         required; relative to the recipe
//               "anim": "AVB.cvr",        optional animation file
//               "offset": [x, y, z],      optional, scene units
//               "frame": N}, …]}          optional fixed frame
// Both return an Error naming the argument or file and what is wrong.
// Part paths are joined to the recipe's folder: `../` climbs out of it and an
// absolute path is used as written (a recipe names inputs to read, like the
// command line; nothing is ever written at those paths).
//
// Caps (README "Reliability"): a recipe file is at most kMaxRecipeBytes and
// lists at most kMaxRecipeParts parts; each part loads a model, so a recipe
// of 100,000 parts would otherwise decode 100,000 files into one scene.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/result.h"

namespace cvrsplat::sheet {

inline constexpr size_t kMaxRecipeParts = 256;         // a game unit has at most a handful
inline constexpr uint64_t kMaxRecipeBytes = 1 << 20;   // 1 MiB; 256 parts need a few KB

struct PartInput {
  std::string file, anim;
  core::Vec3f offset{};
  int frame = -1;  // −1: the sheet's frames
};

struct SheetInput {
  std::string label;   // how the user named it (file, recipe, or the --part list)
  std::string name;    // output and frame-name prefix
  std::string recipe;  // the recipe file, if any
  std::vector<PartInput> parts;
};

core::Result<PartInput> parse_part(const std::string& arg);
core::Result<SheetInput> read_recipe(const std::string& path);

// A single file: name = its stem, one part with ANIM (may be empty).
SheetInput file_input(const std::string& path, const std::string& anim);

}  // namespace cvrsplat::sheet
