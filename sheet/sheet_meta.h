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
// whose meta.image names it (so each loads as an atlas on its own) and whose
// meta.format is its PNG's (layer_pixel_format). The files are committed as one group
// (io/atomic_file.h): every file is first written and synced as a
// temporary, then the PNGs and after them the JSONs are renamed into place.
// Every JSON names the SHA-256 of every layer PNG (meta.cvrsplat.
// layers_sha256), so a reader can tell when a crash or a concurrent run
// left a PNG of one run beside a JSON of another: verify_sheet_json.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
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
  // (layer role, SHA-256 of that PNG file's bytes) in the order of
  // meta.cvrsplat.layers, written as meta.cvrsplat.layers_sha256; filled by
  // write_encoded_sheet_files, left out of the JSON when empty.
  std::vector<std::pair<std::string, std::string>> layer_sha256;
};

// `<name>_f<facing>_<frame:03>`: zero-padded, so names sort in sheet order.
std::string frame_name(const std::string& name, int facing, int frame);

// Compass direction (N, NE, E, … NW) of the model's +c1 side on screen at FACING.
const char* facing_compass(int facing);

// The JSON of SHEET for the layer image IMAGE (a file name) whose pixels are
// PIXEL_FORMAT (TexturePacker's name: RGBA8888, or INDEXED for an 8-bit palette PNG).
std::string sheet_json(const Sheet& sheet, const SheetSpec& spec, const SheetMeta& meta,
                       const std::string& image, const char* pixel_format = "RGBA8888");

// The output files for NAME in DIR, the JSON last of each pair.
std::vector<std::string> sheet_file_names(const SheetSpec& spec, const std::string& name);

// The layers of a sheet and the PNG bytes of one. Unless spec.png_rgba, an
// RGBA layer is a palette PNG when it holds at most 256 RGBA values
// (io::encode_rgba_png_counted): the unit and composite layers of the
// palette colour path, the shadow layer (two values), and a material path
// layer whose shades fit. Decoded to RGBA, every pixel is the sheet's either way.
enum class SheetLayer { unit, indexed, shadow, composite };
core::Result<std::vector<uint8_t>> encode_layer(const Sheet& sheet, const SheetSpec& spec, SheetLayer layer,
                                                int png_level);

// The JSON's meta.format for a layer's PNG bytes: "INDEXED" for a palette
// PNG (TexturePacker's name for 8-bit with a palette and tRNS), else
// "RGBA8888".
const char* layer_pixel_format(std::span<const uint8_t> png);

// A file written with the sheet's, in the same commit (a unit's NAME.unit.json).
struct ExtraFile {
  std::string name;  // file name in DIR
  std::string bytes;
};

// Writes every file, then EXTRA's; returns the paths written. On an error no
// file of the sheet is replaced (a failure while renaming can leave some
// replaced: the hashes tell).
core::Result<std::vector<std::string>> write_sheet_files(const Sheet& sheet,
                                                         const SheetSpec& spec,
                                                         const SheetMeta& meta,
                                                         const std::string& dir, int png_level,
                                                         std::span<const ExtraFile> extra = {});

// The two halves of write_sheet_files, for a caller that writes one sheet's
// PNGs under several names (designs that draw the same pixels):
// encode_sheet makes every layer's PNG and its SHA-256 (NAME and DIR only
// name the file in an Error); write_encoded_sheet_files writes them, the
// JSONs for META's name and EXTRA as one group. The JSONs read SHEET's
// layout (cells, sizes, facings, frames), not its pixels.
struct EncodedSheet {
  std::vector<std::vector<uint8_t>> pngs;                        // per layer, in file order
  std::vector<std::pair<std::string, std::string>> layer_sha256;  // SheetMeta::layer_sha256
};
core::Result<EncodedSheet> encode_sheet(const Sheet& sheet, const SheetSpec& spec, const std::string& name,
                                        const std::string& dir, int png_level);
core::Result<std::vector<std::string>> write_encoded_sheet_files(const Sheet& sheet, const SheetSpec& spec,
                                                                 const SheetMeta& meta, const EncodedSheet& encoded,
                                                                 const std::string& dir,
                                                                 std::span<const ExtraFile> extra = {});

// Checks a sheet JSON against the PNGs beside it: every layer named in
// meta.cvrsplat.layers must exist and hash to its meta.cvrsplat.layers_sha256
// entry. An Error names the first file that does not match (or a JSON that
// names no hashes, from before they were written).
core::Status verify_sheet_json(const std::string& json_path);

}  // namespace cvrsplat::sheet
