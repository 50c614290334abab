#include "sheet/recipe.h"

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/cvr_read.h"
#include "core/text.h"

namespace cvrsplat::sheet {
namespace {

namespace fs = std::filesystem;

bool parse_int(const std::string& s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end || v < 0 || v > 1 << 20) return false;
  out = int(v);
  return true;
}

bool parse_float(const std::string& s, float& out) {
  char* end = nullptr;
  out = std::strtof(s.c_str(), &end);
  return !s.empty() && !*end;
}

// The default sheet name, the file's stem, as valid UTF-8 (core/text.h): it
// names the output files and is written into their JSON, which must agree,
// so a Latin-1 file name gives U+FFFD in both.
std::string sheet_name(const std::string& path) {
  if (core::is_stdin_path(path)) return "stdin";  // `sheet -`: no file name (--name sets one)
  return core::valid_utf8(fs::path(path).stem().string());
}

}  // namespace

core::Result<PartInput> parse_part(const std::string& arg) {
  PartInput p;
  size_t pos = 0;
  bool first = true;
  while (pos <= arg.size()) {
    const size_t comma = arg.find(',', pos);
    const std::string item = arg.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? arg.size() + 1 : comma + 1;
    if (first) {
      p.file = item;
      first = false;
      continue;
    }
    const size_t eq = item.find('=');
    const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (key == "anim" && !value.empty()) {
      p.anim = value;
    } else if (key == "frame") {
      if (!parse_int(value, p.frame))
        return core::make_error(core::ErrorKind::usage, "--part " + arg, "frame= takes a frame number >= 0");
    } else if (key == "offset") {
      const size_t a = value.find(':'), b = a == std::string::npos ? a : value.find(':', a + 1);
      if (b == std::string::npos || !parse_float(value.substr(0, a), p.offset[0]) ||
          !parse_float(value.substr(a + 1, b - a - 1), p.offset[1]) ||
          !parse_float(value.substr(b + 1), p.offset[2]))
        return core::make_error(core::ErrorKind::usage, "--part " + arg, "offset= takes x:y:z");
    } else {
      return core::make_error(core::ErrorKind::usage, "--part " + arg,
                              "unknown key '" + item + "' (anim=FILE, offset=x:y:z, frame=N)");
    }
  }
  if (p.file.empty())
    return core::make_error(core::ErrorKind::usage, "--part " + arg, "the part's file is missing");
  return p;
}

core::Result<SheetInput> read_recipe(const std::string& path) {
  CVRSPLAT_TRY(bytes, core::read_file_bytes(path, kMaxRecipeBytes));
  const nlohmann::json doc = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object())
    return core::make_error(core::ErrorKind::format, path, "not a JSON object");
  SheetInput in;
  in.label = path;
  in.recipe = path;
  in.name = sheet_name(path);
  const fs::path dir = fs::path(path).parent_path();
  if (doc.contains("name")) {
    if (!doc["name"].is_string() || doc["name"].get<std::string>().empty())
      return core::make_error(core::ErrorKind::format, path, "\"name\" must be a non-empty string");
    in.name = doc["name"].get<std::string>();
    if (in.name.find('/') != std::string::npos || in.name == "." || in.name == "..")
      return core::make_error(core::ErrorKind::format, path, "\"name\" must be a file name, not a path");
  }
  if (!doc.contains("parts") || !doc["parts"].is_array() || doc["parts"].empty())
    return core::make_error(core::ErrorKind::format, path, "\"parts\" must be a non-empty array");
  if (doc["parts"].size() > kMaxRecipeParts)
    return core::make_error(core::ErrorKind::limit, path,
                            std::to_string(doc["parts"].size()) + " parts: a recipe may list at most " +
                                std::to_string(kMaxRecipeParts));
  for (size_t i = 0; i < doc["parts"].size(); ++i) {
    const auto& j = doc["parts"][i];
    const std::string where = path + ": parts[" + std::to_string(i) + "]";
    if (!j.is_object() || !j.contains("file") || !j["file"].is_string())
      return core::make_error(core::ErrorKind::format, where, "each part needs \"file\": a string");
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "file" && it.key() != "anim" && it.key() != "offset" && it.key() != "frame")
        return core::make_error(core::ErrorKind::format, where,
                                "unknown key \"" + it.key() + "\" (file, anim, offset, frame)");
    PartInput p;
    p.file = (dir / j["file"].get<std::string>()).string();
    if (j.contains("anim")) {
      if (!j["anim"].is_string())
        return core::make_error(core::ErrorKind::format, where, "\"anim\" must be a string");
      p.anim = (dir / j["anim"].get<std::string>()).string();
    }
    if (j.contains("offset")) {
      const auto& o = j["offset"];
      if (!o.is_array() || o.size() != 3 || !o[0].is_number() || !o[1].is_number() ||
          !o[2].is_number())
        return core::make_error(core::ErrorKind::format, where, "\"offset\" must be [x, y, z]");
      for (int a = 0; a < 3; ++a) p.offset[size_t(a)] = o[size_t(a)].get<float>();
    }
    if (j.contains("frame")) {
      if (!j["frame"].is_number_integer() || j["frame"].get<long long>() < 0)
        return core::make_error(core::ErrorKind::format, where, "\"frame\" must be an integer >= 0");
      p.frame = int(std::min<long long>(j["frame"].get<long long>(), 1 << 20));
    }
    in.parts.push_back(std::move(p));
  }
  return in;
}

SheetInput file_input(const std::string& path, const std::string& anim) {
  SheetInput in;
  in.label = core::input_label(path);
  in.name = sheet_name(path);
  PartInput p;
  p.file = path;
  p.anim = anim;
  in.parts.push_back(std::move(p));
  return in;
}

}  // namespace cvrsplat::sheet
