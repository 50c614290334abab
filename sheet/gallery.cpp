#include "sheet/gallery.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <system_error>

#include "io/atomic_file.h"

namespace cvrsplat::sheet {

// The page template (sheet/gallery.html, embedded at build time by CMake).
extern const char kGalleryPage[];

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr const char* kDataMarker = "/*CVRSPLAT_GALLERY_DATA*/";

bool ends_with(const std::string& s, const char* tail) {
  const size_t n = std::strlen(tail);
  return s.size() >= n && s.compare(s.size() - n, n, tail) == 0;
}

// The whole file, or why not (errno text); at most kGalleryMaxJsonBytes.
core::Result<std::string> read_small(const fs::path& p) {
  std::FILE* f = std::fopen(p.c_str(), "rb");
  if (!f)
    return core::make_error(core::errno_kind(errno), p.string(),
                            std::string("cannot open: ") + std::strerror(errno));
  std::string out;
  char buf[1 << 16];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (out.size() + n > kGalleryMaxJsonBytes) {
      std::fclose(f);
      return core::make_error(core::ErrorKind::limit, p.string(), "larger than the gallery reads (64 MiB)");
    }
    out.append(buf, n);
  }
  const bool bad = std::ferror(f);
  const int err = errno;
  std::fclose(f);
  if (bad)
    return core::make_error(core::ErrorKind::io, p.string(),
                            std::string("cannot read: ") + std::strerror(err));
  return out;
}

// A parsed JSON object, or null when the text is not JSON or not an object.
Json parse_object(const std::string& text) {
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  return j.is_object() ? j : Json();
}

const Json* find_path(const Json& j, std::initializer_list<const char*> keys) {
  const Json* at = &j;
  for (const char* k : keys) {
    if (!at->is_object()) return nullptr;
    auto it = at->find(k);
    if (it == at->end()) return nullptr;
    at = &*it;
  }
  return at;
}

std::string string_at(const Json& j, std::initializer_list<const char*> keys) {
  const Json* v = find_path(j, keys);
  return v && v->is_string() ? v->get<std::string>() : std::string();
}

// Valid JSON TEXT as written, keys in their order, without the whitespace
// between tokens. Inside <script>, "</script" or "<!--" in a string would
// change how HTML reads the element, so every '<' (only ever inside a string
// in valid JSON) becomes \u003c, the same string to a JSON parser.
void append_compact(std::string& out, const std::string& text) {
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '<') {
        out += "\\u003c";
        continue;
      }
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
      out += c;
    } else if (c != ' ' && c != '\t' && c != '\n' && c != '\r') {
      out += c;
    }
  }
}

std::string dump(const Json& j) {
  std::string out;
  append_compact(out, j.dump(-1, ' ', false, Json::error_handler_t::replace));
  return out;
}

struct Found {
  std::string folder;                               // from DIR, "" or ending in '/'
  std::string base;                                 // meta.cvrsplat.name
  std::string file;
  std::string text;                                 // the unit layer's JSON, as written
  std::string image;                                // its meta.image
  std::map<std::string, std::string> layer_images;  // layer -> its PNG, from that layer's JSON
};

// The sheet JSONs of DIR (and with RECURSIVE of its folders, see gallery.h), sorted.
core::Result<std::vector<fs::path>> sheet_jsons(const std::string& dir, bool recursive) {
  std::error_code ec;
  std::vector<fs::path> files;
  auto keep = [&](const fs::directory_entry& e) {
    const std::string n = e.path().filename().string();
    if (ends_with(n, ".json") && !ends_with(n, ".unit.json") && e.is_regular_file(ec)) files.push_back(e.path());
  };
  if (recursive) {
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it.depth() >= kGalleryMaxDepth) it.disable_recursion_pending();
      keep(*it);
    }
  } else {
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) keep(*it);
  }
  if (ec) return core::make_error(core::ErrorKind::io, dir, "cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

core::Result<Gallery> gallery_page(const std::string& dir, bool recursive) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (!fs::is_directory(status))
    return core::make_error(
        status.type() == fs::file_type::not_found ? core::ErrorKind::not_found : core::ErrorKind::io, dir,
        ec ? "not a folder: " + ec.message() : std::string("not a folder"));
  CVRSPLAT_TRY(files, sheet_jsons(dir, recursive));

  Gallery g;
  std::map<std::string, Found> sheets;  // by meta.cvrsplat.name
  struct Layer {
    std::string sheet, layer, image;
  };
  std::vector<Layer> layers;
  for (const fs::path& p : files) {
    // Paths from DIR: a sheet of a folder below is SUB/NAME, its images SUB/IMAGE.
    std::string folder = p.parent_path().lexically_relative(dir).generic_string();
    folder = folder.empty() || folder == "." ? std::string{} : folder + "/";
    const std::string file = folder + p.filename().string();
    auto text = read_small(p);
    if (!text) {
      g.skipped.push_back(file + ": " + text.error().message);
      continue;
    }
    const Json j = parse_object(*text);
    const Json* block = find_path(j, {"meta", "cvrsplat"});
    if (string_at(j, {"meta", "app"}) != "cvrsplat" || !block || !block->is_object() ||
        !find_path(j, {"frames"})) {
      if (file != "index.json") g.skipped.push_back(file + ": not a cvrsplat sheet");
      continue;
    }
    const std::string base = string_at(*block, {"name"}), name = folder + base;
    const std::string image = string_at(j, {"meta", "image"});
    const Json* named = find_path(*block, {"layers"});
    std::string layer;
    if (named && named->is_object())
      for (const auto& [k, v] : named->items())
        if (v.is_string() && v.get<std::string>() == image) layer = k;
    if (layer.empty()) {
      g.skipped.push_back(file + ": meta.image is none of meta.cvrsplat.layers");
      continue;
    }
    if (layer != "unit") {
      layers.push_back({name, layer, folder + image});
      continue;
    }
    Found& f = sheets[name];
    f.folder = folder;
    f.base = base;
    f.file = file;
    f.image = folder + image;
    f.text = std::move(*text);
  }
  for (const Layer& l : layers) {
    auto it = sheets.find(l.sheet);
    if (it == sheets.end()) continue;  // a layer without its sheet's NAME.json
    it->second.layer_images[l.layer] = l.image;
  }

  // {"sheets": [{"name", "json", "images": {layer: png}, "unit"?, "sheet"}]}, the
  // two JSON files embedded as written (only their whitespace dropped).
  std::string data = "{\"sheets\":[";
  for (auto& [name, f] : sheets) {
    Json images{{"unit", f.image}};
    for (const auto& [k, v] : f.layer_images) images[k] = v;
    if (g.sheets++) data += ',';
    data += "{\"name\":" + dump(name) + ",\"json\":" + dump(f.file) + ",\"images\":" + dump(images);
    const fs::path unit = fs::path(dir) / f.folder / (f.base + ".unit.json");
    if (fs::is_regular_file(unit, ec)) {
      auto text = read_small(unit);
      if (text && !parse_object(*text).is_null()) {
        data += ",\"unit\":";
        append_compact(data, *text);
      } else {
        g.skipped.push_back(f.folder + unit.filename().string() + ": " + (text ? "not a JSON object" : text.error().message));
      }
    }
    data += ",\"sheet\":";
    append_compact(data, f.text);
    data += '}';
  }
  data += "]}";

  std::string page = kGalleryPage;
  const size_t at = page.find(kDataMarker);
  if (at == std::string::npos)
    return core::make_error(core::ErrorKind::format, "the gallery template has no data marker");
  page.replace(at, std::strlen(kDataMarker), data);
  g.html = std::move(page);
  return g;
}

core::Result<Gallery> write_gallery(const std::string& dir, bool recursive) {
  CVRSPLAT_TRY(g, gallery_page(dir, recursive));
  const std::string path = (fs::path(dir) / "index.html").string();
  CVRSPLAT_RETURN_IF_ERROR(
      io::write_file_atomic(path, {reinterpret_cast<const uint8_t*>(g.html.data()), g.html.size()}));
  return g;
}

}  // namespace cvrsplat::sheet
