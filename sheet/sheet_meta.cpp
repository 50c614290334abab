#include "sheet/sheet_meta.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/cvr_read.h"  // read_file_bytes
#include "io/sha256.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "io/png_io.h"
#include "render/shadow.h"
#include "render/stage_stats.h"

namespace cvrsplat::sheet {
namespace {

using Json = nlohmann::ordered_json;

// A float32 as the double that prints like it (shortest round trip of the float).
double tidy(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  *r.ptr = 0;
  return std::strtod(buf, nullptr);
}

Json vec(const core::Vec3f& v) { return Json::array({tidy(v[0]), tidy(v[1]), tidy(v[2])}); }

Json rect(int x, int y, int w, int h) { return Json{{"x", x}, {"y", y}, {"w", w}, {"h", h}}; }

const char* light_name(render::LightModel m) {
  switch (m) {
    case render::LightModel::engine: return "engine";
    case render::LightModel::lambert: return "lambert";
    case render::LightModel::flat: return "flat";
  }
  return "?";
}

std::string layer_name(const std::string& name, const char* suffix, const char* ext) {
  return name + suffix + ext;
}

// The layers of SPEC in file order: role, file-name suffix, layer.
struct Layer {
  const char* role;
  const char* suffix;
  SheetLayer layer;
};
std::vector<Layer> sheet_layers(const SheetSpec& spec) {
  std::vector<Layer> layers = {{"unit", "", SheetLayer::unit}};
  if (spec.indexed) layers.push_back({"indexed", "_indexed", SheetLayer::indexed});
  if (spec.shadow || spec.composite) layers.push_back({"shadow", "_shadow", SheetLayer::shadow});
  if (spec.composite) layers.push_back({"composite", "_composite", SheetLayer::composite});
  return layers;
}

Json frame_json(const Sheet& s, const SheetCell& c) {
  Json f;
  f["frame"] = rect(c.x, c.y, c.w, c.h);
  f["rotated"] = false;
  f["trimmed"] = c.trimmed;
  f["spriteSourceSize"] = rect(c.trim_x, c.trim_y, c.w, c.h);
  f["sourceSize"] = Json{{"w", s.cell.width}, {"h", s.cell.height}};
  // Normalised to sourceSize (the untrimmed cell), as TexturePacker writes
  // it; PixiJS and older Phaser read the same point as "anchor".
  const Json pivot{{"x", double(s.cell.ax) / s.cell.width}, {"y", double(s.cell.ay) / s.cell.height}};
  f["pivot"] = pivot;
  f["anchor"] = pivot;
  return f;
}

Json cvrsplat_block(const Sheet& s, const SheetSpec& spec, const SheetMeta& meta) {
  const render::ViewSpec& v = spec.view;
  Json b;
  b["tool_version"] = CVRSPLAT_VERSION;
  b["name"] = meta.name;
  if (!meta.recipe.empty()) b["recipe"] = meta.recipe;
  Json src = Json::array();
  for (const auto& f : meta.sources)
    src.push_back(Json{{"role", f.role}, {"file", f.path}, {"sha256", f.sha256}});
  b["sources"] = src;
  Json facings = Json::array();
  for (size_t r = 0; r < s.facings.size(); ++r) {
    const int k = s.facings[r];
    facings.push_back(Json{{"row", r}, {"facing", k}, {"front_points", facing_compass(k)},
                           {"rotate_angle", (k + 3) & 7}});
  }
  b["facings"] = facings;
  b["frames"] = s.frames;
  b["anchor"] = Json{{"x", s.cell.ax}, {"y", s.cell.ay}};
  b["cell"] = Json{{"w", s.cell.width}, {"h", s.cell.height}};
  b["layout"] = spec.layout == SheetLayout::packed ? "packed" : "grid";
  b["padding"] = spec.padding;
  b["zoom"] = v.zoom;
  b["scale"] = tidy(render::view_scale(v));
  b["lod"] = v.lod;
  b["offset"] = vec(v.offset);
  b["light_model"] = light_name(v.light_model);
  b["light"] = vec(v.light);
  b["shadow_light"] = vec(v.shadow_light.value_or(render::kBuiltinLight));
  if (v.light_model == render::LightModel::lambert) b["light_travels"] = v.light_travels;
  if (v.light_model == render::LightModel::flat) b["level"] = v.level;
  b["colour"] = v.colour == render::ColourPath::material ? "material" : "palette";
  b["splat"] = v.splat == render::SplatMode::cover ? "cover" : "engine";
  Json layers;
  for (const Layer& l : sheet_layers(spec)) layers[l.role] = layer_name(meta.name, l.suffix, ".png");
  b["layers"] = layers;
  if (!meta.layer_sha256.empty()) {
    Json hashes;
    for (const auto& [role, hex] : meta.layer_sha256) hashes[role] = hex;
    b["layers_sha256"] = hashes;
  }
  if (spec.shadow || spec.composite)
    b["shadow"] = Json{{"vector", vec(render::shadow_vector(v))}, {"alpha", spec.shadow_alpha}};
  return b;
}

}  // namespace

std::string frame_name(const std::string& name, int facing, int frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_f%d_%03d", facing, frame);
  return name + buf;
}

const char* facing_compass(int facing) {
  // cvr-format §4.4: facing 0 turns the model's front (+c1) to the camera,
  // screen-down (S); Rz(45°) turns it toward −c0, so k counts clockwise from S.
  static const char* const names[8] = {"N", "NE", "E", "SE", "S", "SW", "W", "NW"};
  return names[(facing + 4) & 7];
}

std::string sheet_json(const Sheet& s, const SheetSpec& spec, const SheetMeta& meta,
                       const std::string& image, const char* pixel_format) {
  Json doc;
  Json frames = meta.format == MetaFormat::hash ? Json::object() : Json::array();
  for (size_t i = 0; i < s.cells.size(); ++i) {
    const SheetCell& c = s.cells[i];
    const std::string n = frame_name(meta.name, c.facing, c.frame);
    if (meta.format == MetaFormat::hash) {
      frames[n] = frame_json(s, c);
      continue;
    }
    // Phaser's createFromAseprite takes frame i of a tag as the texture frame
    // named i.toString() and reads its `duration` (AnimationManager.js).
    const bool ase = meta.format == MetaFormat::aseprite;
    Json f{{"filename", ase ? std::to_string(i) : n}};
    f.update(frame_json(s, c));
    if (ase) f["duration"] = kAsepriteFrameMs;
    frames.push_back(f);
  }
  doc["frames"] = frames;
  Json m;
  m["app"] = "cvrsplat";
  m["version"] = "1.0";
  m["image"] = image;
  m["format"] = pixel_format;
  m["size"] = Json{{"w", s.width}, {"h", s.height}};
  m["scale"] = "1";
  Json tags = Json::array();
  const int cols = int(s.frames.size());
  for (size_t r = 0; r < s.facings.size(); ++r) {
    char name[16];
    std::snprintf(name, sizeof name, "_f%d", s.facings[r]);
    tags.push_back(Json{{"name", meta.name + name},
                        {"from", int(r) * cols},
                        {"to", int(r) * cols + cols - 1},
                        {"direction", "forward"}});
  }
  m["frameTags"] = tags;
  m["cvrsplat"] = cvrsplat_block(s, spec, meta);
  doc["meta"] = m;
  return io::json_text(doc, 1, '\t') + "\n";
}

std::vector<std::string> sheet_file_names(const SheetSpec& spec, const std::string& name) {
  std::vector<std::string> out;
  for (const Layer& l : sheet_layers(spec)) {
    out.push_back(layer_name(name, l.suffix, ".png"));
    out.push_back(layer_name(name, l.suffix, ".json"));
  }
  return out;
}

core::Result<std::vector<uint8_t>> encode_layer(const Sheet& sheet, const SheetSpec& spec, SheetLayer layer,
                                                int png_level) {
  switch (layer) {
    case SheetLayer::indexed:
      return io::encode_indexed_png(sheet.index, &sheet.coverage, sheet.palette, png_level);
    case SheetLayer::shadow:
      // Black at one alpha on a transparent field: two values in either colour path.
      return spec.png_rgba ? io::encode_rgba_png(sheet.shadow, png_level)
                           : io::encode_rgba_png_counted(sheet.shadow, png_level);
    case SheetLayer::composite:  // the unit's values and the shadow's: at most 258
    case SheetLayer::unit:
      break;
  }
  const render::ImageRgba8& rgba = layer == SheetLayer::unit ? sheet.rgba : sheet.composite;
  // The palette path's unit is its palette's colours, opaque, and the
  // background; a 16-bit path unit is its few materials' shades (VI.cvr's
  // material sheet: under 256). They are counted rather than taken from the
  // indices: keeping the index and coverage planes for it cost the layout
  // stage more than the count costs the PNG stage (bench/NOTES.md "PNG").
  // Over 256 values the count gives up and the layer is RGBA.
  return spec.png_rgba ? io::encode_rgba_png(rgba, png_level) : io::encode_rgba_png_counted(rgba, png_level);
}

const char* layer_pixel_format(std::span<const uint8_t> png) {
  return io::is_palette_png(png) ? "INDEXED" : "RGBA8888";
}

namespace {

std::string in_dir(const std::string& dir, const std::string& file) {
  return (std::filesystem::path(dir) / file).string();
}

std::span<const uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

}  // namespace

core::Result<EncodedSheet> encode_sheet(const Sheet& sheet, const SheetSpec& spec, const std::string& name,
                                        const std::string& dir, int png_level) {
  // A sheet with no pixel drawn (an animation-only file, an empty or fully
  // hidden model, non-finite poses) is an error unless asked for: writing it
  // and reporting "ok" hid the problem.
  if (!spec.allow_empty && !render::any_pixel(sheet.rgba, [](const render::Rgba8& p) { return p.a != 0; }))
    return core::make_error(core::ErrorKind::usage, name,
                            "nothing to draw: no voxel is visible in any cell (an animation-only or empty "
                            "model?); --allow-empty writes the empty sheet");
  // Every PNG encoded first, so each JSON can name every layer's hash.
  EncodedSheet out;
  for (const Layer& l : sheet_layers(spec)) {
    auto bytes = render::timed(render::Stage::png, [&] { return encode_layer(sheet, spec, l.layer, png_level); });
    if (!bytes) {
      bytes.error().file = in_dir(dir, layer_name(name, l.suffix, ".png"));
      return bytes.error();
    }
    out.layer_sha256.emplace_back(l.role, io::sha256_hex(*bytes));
    out.pngs.push_back(std::move(*bytes));
  }
  return out;
}

core::Result<std::vector<std::string>> write_encoded_sheet_files(const Sheet& sheet, const SheetSpec& spec,
                                                                 const SheetMeta& meta, const EncodedSheet& encoded,
                                                                 const std::string& dir,
                                                                 std::span<const ExtraFile> extra) {
  const std::vector<Layer> layers = sheet_layers(spec);
  SheetMeta hashed = meta;
  hashed.layer_sha256 = encoded.layer_sha256;
  io::AtomicGroup group;
  std::vector<std::string> written;
  for (size_t i = 0; i < layers.size(); ++i) {
    const std::string png = in_dir(dir, layer_name(meta.name, layers[i].suffix, ".png"));
    CVRSPLAT_RETURN_IF_ERROR(group.add(png, encoded.pngs[i]));
    written.push_back(png);
  }
  for (size_t i = 0; i < layers.size(); ++i) {
    const Layer& l = layers[i];
    // Every layer's JSON, the indexed one too, so each loads as an atlas on its own.
    const std::string text = sheet_json(sheet, spec, hashed, layer_name(meta.name, l.suffix, ".png"),
                                        layer_pixel_format(encoded.pngs[i]));
    const std::string json = in_dir(dir, layer_name(meta.name, l.suffix, ".json"));
    CVRSPLAT_RETURN_IF_ERROR(group.add(json, as_bytes(text)));
    written.push_back(json);
  }
  for (const ExtraFile& f : extra) {
    const std::string file = in_dir(dir, f.name);
    CVRSPLAT_RETURN_IF_ERROR(group.add(file, as_bytes(f.bytes)));
    written.push_back(file);
  }
  CVRSPLAT_RETURN_IF_ERROR(group.commit());
  return written;
}

core::Result<std::vector<std::string>> write_sheet_files(const Sheet& sheet, const SheetSpec& spec,
                                                         const SheetMeta& meta, const std::string& dir, int png_level,
                                                         std::span<const ExtraFile> extra) {
  CVRSPLAT_TRY(encoded, encode_sheet(sheet, spec, meta.name, dir, png_level));
  return write_encoded_sheet_files(sheet, spec, meta, encoded, dir, extra);
}

core::Status verify_sheet_json(const std::string& json_path) {
  CVRSPLAT_TRY(bytes, core::read_file_bytes(json_path));
  const Json doc = Json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object())
    return core::make_error(core::ErrorKind::format, json_path, "not a JSON object");
  const auto meta = doc.find("meta");
  if (meta == doc.end() || !meta->is_object() || !meta->contains("cvrsplat"))
    return core::make_error(core::ErrorKind::not_found, json_path, "no meta.cvrsplat");
  const Json& block = (*meta)["cvrsplat"];
  if (!block.contains("layers") || !block["layers"].is_object())
    return core::make_error(core::ErrorKind::not_found, json_path, "no meta.cvrsplat.layers");
  if (!block.contains("layers_sha256") || !block["layers_sha256"].is_object())
    return core::make_error(core::ErrorKind::not_found, json_path,
                            "names no layer SHA-256 (meta.cvrsplat.layers_sha256)");
  const Json& hashes = block["layers_sha256"];
  const std::filesystem::path dir = std::filesystem::path(json_path).parent_path();
  for (const auto& [role, file] : block["layers"].items()) {
    if (!file.is_string() || !hashes.contains(role) || !hashes[role].is_string())
      return core::make_error(core::ErrorKind::not_found, json_path, "layer " + role + " has no SHA-256");
    const std::string png = (dir / file.get<std::string>()).string();
    CVRSPLAT_TRY(got, io::sha256_file(png));
    if (got != hashes[role].get<std::string>())
      return core::make_error(core::ErrorKind::format, json_path,
                              png + " does not match this JSON (SHA-256 " + got + ", the JSON names " +
                                  hashes[role].get<std::string>() + "): the two are from different runs");
  }
  return core::Ok{};
}

}  // namespace cvrsplat::sheet
