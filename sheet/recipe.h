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
#pragma once

#include <string>
#include <vector>

#include "core/model.h"
#include "core/result.h"

namespace cvrsplat::sheet {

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
