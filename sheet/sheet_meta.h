// cvrsplat::sheet — sheet metadata (JSON) and the sheet's files on disk.
//
// sheet_json writes the TexturePacker "JSON Hash" layout that Phaser and
// PixiJS read (`frames.{name}` with frame, rotated:false, trimmed,
// spriteSourceSize, sourceSize, pivot normalised to the cell and the same
// point as "anchor" for PixiJS), or with
// MetaFormat::array the "JSON Array" variant (`frames: [{filename, …}]`),
// or with MetaFormat::aseprite Aseprite's own array export as Phaser's
// `load.aseprite` + `anims.createFromAseprite` read it: each frame named by
// its index in sheet order (Aseprite's item filename "{frame}") with a
// `duration` in ms — the two keys createFromAseprite looks frames up by.
// `meta` has app, version, image, format, size, scale, frameTags (one per
// facing: {name, from, to, direction} as Aseprite writes them, from/to
// indexing the frames in sheet order) and a `cvrsplat` block:
// the sources with their SHA-256, each facing with the compass direction the
// model's front (+c1, cvr-format §4.4) points to on screen, the view
// options, the anchor in cell pixels, the cell size and the layer images.
// Keys are written in a fixed order and numbers in shortest round-trip form,
// so the same sheet always gives the same bytes.
//
// write_sheet_files writes NAME.png (+ NAME_indexed.png, NAME_shadow.png,
// NAME_composite.png as the spec asks) and, for each image, a JSON beside it
// whose meta.image names it (so each loads as an atlas on its own; the
// indexed one says format "INDEXED"); every file atomically
// (io/atomic_file.h), the JSON after its PNG.
#pragma once

#include <string>
#include <vector>

#include "core/result.h"
#include "sheet/sheet.h"

namespace cvrsplat::sheet {

enum class MetaFormat { hash, array, aseprite };

// Aseprite's default frame duration, written with MetaFormat::aseprite.
inline constexpr int kAsepriteFrameMs = 100;

struct SheetSource {
  std::string role;    // "model", "anim", or "part N" / "part N anim"
  std::string path;
  std::string sha256;
};

struct SheetMeta {
  std::string name;                 // sheet and frame-name prefix
  std::vector<SheetSource> sources;
  MetaFormat format = MetaFormat::hash;
  std::string recipe;               // recipe file, when the scene came from one
};

// `<name>_f<facing>_<frame:03>`: zero-padded, so names sort in sheet order.
std::string frame_name(const std::string& name, int facing, int frame);

// Compass direction (N, NE, E, … NW) of the model's +c1 side on screen at FACING.
const char* facing_compass(int facing);

// The JSON of SHEET for the layer image IMAGE (a file name) whose pixels are
// PIXEL_FORMAT (TexturePacker's name: RGBA8888, or INDEXED for the 8-bit PNG).
std::string sheet_json(const Sheet& sheet, const SheetSpec& spec, const SheetMeta& meta,
                       const std::string& image, const char* pixel_format = "RGBA8888");

// The output files for NAME in DIR, the JSON last of each pair.
std::vector<std::string> sheet_file_names(const SheetSpec& spec, const std::string& name);

// Writes every file; returns the paths written. Stops at the first error.
core::Result<std::vector<std::string>> write_sheet_files(const Sheet& sheet,
                                                         const SheetSpec& spec,
                                                         const SheetMeta& meta,
                                                         const std::string& dir, int png_level);

}  // namespace cvrsplat::sheet
