#include "import/cvr_meta.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <stdexcept>

namespace cvrsplat::import {
namespace {

using json = nlohmann::ordered_json;

// A fault in untrusted sidecar text: thrown inside parse_meta only, turned
// into the Error it returns (nlohmann's type errors are caught the same way).
struct Bad : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<uint8_t>& b) {
  std::string s;
  s.reserve((b.size() + 2) / 3 * 4);
  for (size_t i = 0; i < b.size(); i += 3) {
    const uint32_t v = uint32_t(b[i]) << 16 | (i + 1 < b.size() ? uint32_t(b[i + 1]) << 8 : 0) |
                       (i + 2 < b.size() ? b[i + 2] : 0);
    s += kB64[v >> 18];
    s += kB64[(v >> 12) & 63];
    s += i + 1 < b.size() ? kB64[(v >> 6) & 63] : '=';
    s += i + 2 < b.size() ? kB64[v & 63] : '=';
  }
  return s;
}

std::vector<uint8_t> unbase64(const std::string& s, const std::string& where) {
  if (s.size() % 4) throw Bad(where + ": base64 length is not a multiple of 4");
  std::vector<uint8_t> out;
  out.reserve(s.size() / 4 * 3);
  for (size_t i = 0; i < s.size(); i += 4) {
    uint32_t v = 0;
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s[i + k];
      int d;
      if (c == '=' && i + 4 == s.size() && k >= 2) { d = 0; ++pad; }
      else if (pad) throw Bad(where + ": base64 data after '='");
      else if (const char* p = std::strchr(kB64, c); c && p) d = int(p - kB64);
      else throw Bad(where + ": not base64");
      v = v << 6 | uint32_t(d);
    }
    out.push_back(uint8_t(v >> 16));
    if (pad < 2) out.push_back(uint8_t(v >> 8));
    if (pad < 1) out.push_back(uint8_t(v));
  }
  return out;
}

double finite(float v) {
  if (!std::isfinite(v)) throw Bad("a non-finite float cannot be written to JSON");
  return v;
}

json vec(const core::Vec3s& v) { return json::array({v[0], v[1], v[2]}); }
template <size_t N>
json floats(const std::array<float, N>& a) {
  json j = json::array();
  for (float v : a) j.push_back(finite(v));
  return j;
}

json table(const uint16_t* t) {  // [24][256]
  json j = json::array();
  for (int l = 0; l < core::kLevels; ++l)
    j.push_back(std::vector<uint16_t>(t + l * core::kColours, t + (l + 1) * core::kColours));
  return j;
}

json block_json(const core::LodBlock& b, bool lod0) {
  json chains = json::array();
  for (const core::Chain& c : b.chains) {
    std::vector<uint8_t> steps(b.voxels.dir.begin() + c.first, b.voxels.dir.begin() + c.first + c.count);
    chains.push_back({{"origin", vec(c.origin)}, {"bbox_min", vec(c.bbox_min)},
                      {"bbox_extent", vec(c.bbox_extent)}, {"start", vec(c.start)},
                      {"entries", c.entries}, {"steps", base64(steps)}});
  }
  json j = {{"flags", b.flags},
            {"units_per_voxel", finite(b.units_per_voxel)},
            {"bbox_min", vec(b.bbox_min)},
            {"bbox_extent", vec(b.bbox_extent)},
            {"start", vec(b.start)},
            {"declared_count", b.declared_count},
            {"chains", chains}};
  if (!lod0) {  // LOD 0's normals and colours are in the position table
    std::vector<uint8_t> normals;
    for (uint16_t n : b.voxels.normal) { normals.push_back(uint8_t(n)); normals.push_back(uint8_t(n >> 8)); }
    j["normals"] = base64(normals);
    j["colours"] = base64(std::vector<uint8_t>(b.voxels.colour.begin(), b.voxels.colour.end()));
  }
  return j;
}

// ---- reading ----

template <class T>
T int_in(const json& j, const std::string& where, int64_t lo, int64_t hi) {
  if (!j.is_number_integer()) throw Bad(where + ": expected an integer");
  const int64_t v = j.get<int64_t>();
  if (v < lo || v > hi) throw Bad(where + ": " + std::to_string(v) + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return T(v);
}
float float_of(const json& j, const std::string& where) {
  if (!j.is_number()) throw Bad(where + ": expected a number");
  return float(j.get<double>());
}
const json& at(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Bad(where + ": missing \"" + key + "\"");
  return j[key];
}
const json& array_of(const json& j, const std::string& where, size_t n = SIZE_MAX) {
  if (!j.is_array()) throw Bad(where + ": expected an array");
  if (n != SIZE_MAX && j.size() != n) throw Bad(where + ": expected " + std::to_string(n) + " elements");
  return j;
}
std::string string_of(const json& j, const std::string& where) {
  if (!j.is_string()) throw Bad(where + ": expected a string");
  return j.get<std::string>();
}
core::Vec3s vec_of(const json& j, const std::string& where) {
  array_of(j, where, 3);
  core::Vec3s v;
  for (int a = 0; a < 3; ++a) v[a] = int_in<int16_t>(j[a], where, -32768, 32767);
  return v;
}
template <size_t N>
std::array<float, N> floats_of(const json& j, const std::string& where) {
  array_of(j, where, N);
  std::array<float, N> v;
  for (size_t i = 0; i < N; ++i) v[i] = float_of(j[i], where);
  return v;
}
template <class T>
void table_of(const json& j, const std::string& where, T* out, int64_t hi) {
  array_of(j, where, core::kLevels);
  for (int l = 0; l < core::kLevels; ++l) {
    array_of(j[l], where, core::kColours);
    for (int c = 0; c < core::kColours; ++c) out[l * core::kColours + c] = int_in<T>(j[l][c], where, 0, hi);
  }
}

core::LodBlock block_of(const json& j, const std::string& where, bool lod0) {
  core::LodBlock b;
  b.flags = int_in<uint32_t>(at(j, "flags", where), where + ".flags", 0, 0xB);
  if (b.flags & core::kFlagSubBlocks) throw Bad(where + ".flags: sub-blocks (4) are not supported");
  b.units_per_voxel = float_of(at(j, "units_per_voxel", where), where + ".units_per_voxel");
  b.bbox_min = vec_of(at(j, "bbox_min", where), where + ".bbox_min");
  b.bbox_extent = vec_of(at(j, "bbox_extent", where), where + ".bbox_extent");
  b.start = vec_of(at(j, "start", where), where + ".start");
  b.declared_count = int_in<uint32_t>(at(j, "declared_count", where), where + ".declared_count", 0, UINT32_MAX);
  const json& chains = array_of(at(j, "chains", where), where + ".chains");
  if (!b.jump_groups() && chains.size() != 1) throw Bad(where + ".chains: a block without jump groups has one chain");
  const auto& steps = core::direction_steps();
  for (size_t k = 0; k < chains.size(); ++k) {
    const std::string w = where + ".chains[" + std::to_string(k) + "]";
    const json& jc = chains[k];
    core::Chain c;
    c.origin = vec_of(at(jc, "origin", w), w + ".origin");
    c.bbox_min = vec_of(at(jc, "bbox_min", w), w + ".bbox_min");
    c.bbox_extent = vec_of(at(jc, "bbox_extent", w), w + ".bbox_extent");
    c.start = vec_of(at(jc, "start", w), w + ".start");
    c.entries = int_in<uint32_t>(at(jc, "entries", w), w + ".entries", 0, UINT32_MAX);
    const std::vector<uint8_t> dirs = unbase64(string_of(at(jc, "steps", w), w + ".steps"), w + ".steps");
    c.first = uint32_t(b.voxels.size());
    c.count = uint32_t(dirs.size());
    if (c.entries != c.count + ((b.flags & core::kFlagStop) ? 1u : 0u))
      throw Bad(w + ".entries: does not match the steps (and the STOP of flag 8)");
    int p[3] = {c.start[0], c.start[1], c.start[2]};
    for (uint8_t d : dirs) {  // move, then plot (cvr-format §2)
      if (d >= core::kDirStop) throw Bad(w + ".steps: direction code above 25");
      p[0] += steps[d].dx; p[1] += steps[d].dy; p[2] += steps[d].dz;
      for (int a = 0; a < 3; ++a)
        if (p[a] < -32768 || p[a] > 32767) throw Bad(w + ".steps: the walk leaves int16");
      b.voxels.x.push_back(int16_t(p[0]));
      b.voxels.y.push_back(int16_t(p[1]));
      b.voxels.z.push_back(int16_t(p[2]));
      b.voxels.dir.push_back(d);
    }
    b.chains.push_back(c);
  }
  const size_t n = b.voxels.size();
  if (lod0) {
    b.voxels.normal.resize(n);  // filled from the position table
    b.voxels.colour.resize(n);
  } else {
    const auto normals = unbase64(string_of(at(j, "normals", where), where + ".normals"), where + ".normals");
    const auto colours = unbase64(string_of(at(j, "colours", where), where + ".colours"), where + ".colours");
    if (normals.size() != 2 * n || colours.size() != n) throw Bad(where + ": normals/colours do not match the steps");
    for (size_t i = 0; i < n; ++i) {
      const uint16_t code = uint16_t(normals[2 * i] | normals[2 * i + 1] << 8);
      if (code > 2047) throw Bad(where + ".normals: code above 2047");
      b.voxels.normal.push_back(code);
      b.voxels.colour.push_back(colours[i]);
    }
  }
  return b;
}

uint64_t key(int x, int y, int z) {
  return uint64_t(uint16_t(x)) << 32 | uint64_t(uint16_t(y)) << 16 | uint16_t(z);
}

CvrMeta parse(const json& j) {
  if (string_of(at(j, "schema", "$"), "$.schema") != kMetaSchema) throw Bad("$.schema: not a cvrsplat sidecar");
  const int version = int_in<int>(at(j, "version", "$"), "$.version", 0, INT32_MAX);
  if (version != kMetaVersion)
    throw Bad("$.version: sidecar version " + std::to_string(version) + " (this build reads " + std::to_string(kMetaVersion) + ")");
  CvrMeta meta;
  core::Model& m = meta.model;
  const json& h = at(j, "header", "$");
  m.version = float_of(at(h, "version", "$.header"), "$.header.version");
  m.db_name = string_of(at(h, "db_name", "$.header"), "$.header.db_name");
  m.palette_name = string_of(at(h, "palette_name", "$.header"), "$.header.palette_name");
  m.scene_name = string_of(at(h, "scene_name", "$.header"), "$.header.scene_name");
  m.first_index = int_in<uint8_t>(at(h, "first_index", "$.header"), "$.header.first_index", 0, 255);
  m.last_index = int_in<uint8_t>(at(h, "last_index", "$.header"), "$.header.last_index", 0, 255);
  m.declared_objects = int_in<uint32_t>(at(h, "declared_objects", "$.header"), "$.header.declared_objects", 0, UINT32_MAX);
  m.frames = int_in<uint32_t>(at(h, "frames", "$.header"), "$.header.frames", 0, UINT32_MAX);
  const json& p255 = array_of(at(j, "palette_255", "$"), "$.palette_255", 3);
  for (int a = 0; a < 3; ++a) m.palette[255][a] = int_in<uint8_t>(p255[a], "$.palette_255", 0, 255);
  table_of(at(j, "shade", "$"), "$.shade", m.shade.data(), 255);
  const json& mat = at(j, "material", "$");
  if (!mat.is_null()) {
    core::Material t;
    t.count = int_in<uint16_t>(at(mat, "count", "$.material"), "$.material.count", 0, 65535);
    t.unknown = int_in<uint16_t>(at(mat, "unknown", "$.material"), "$.material.unknown", 0, 65535);
    table_of(at(mat, "table", "$.material"), "$.material.table", t.table.data(), 65535);
    m.material = t;
  }
  const json& objects = array_of(at(j, "objects", "$"), "$.objects");
  for (size_t o = 0; o < objects.size(); ++o) {
    const std::string w = "$.objects[" + std::to_string(o) + "]";
    const json& jo = objects[o];
    core::Object obj;
    ObjectMeta om;
    obj.name = string_of(at(jo, "name", w), w + ".name");
    const json& anim = at(jo, "animation", w);
    if (!anim.is_null()) {
      obj.has_animation = true;
      const json& fl = array_of(at(anim, "flags", w), w + ".animation.flags", m.frames);
      const json& lo = array_of(at(anim, "location", w), w + ".animation.location", m.frames);
      const json& mx = array_of(at(anim, "matrix", w), w + ".animation.matrix", m.frames);
      for (size_t f = 0; f < fl.size(); ++f) {
        obj.anim.flags.push_back(int_in<uint8_t>(fl[f], w + ".animation.flags", 0, 255));
        obj.anim.location.push_back(floats_of<3>(lo[f], w + ".animation.location"));
        obj.anim.matrix.push_back(floats_of<9>(mx[f], w + ".animation.matrix"));
      }
    }
    const json& lods = array_of(at(jo, "lods", w), w + ".lods");
    for (size_t l = 0; l < lods.size(); ++l)
      obj.lods.push_back(block_of(lods[l], w + ".lods[" + std::to_string(l) + "]", l == 0));
    if (!obj.lods.empty()) {
      om.node_name = string_of(at(jo, "node", w), w + ".node");
      const json& pl = at(jo, "placement", w);
      const json& r = array_of(at(pl, "rotation", w), w + ".placement.rotation", 9);
      const json& t = array_of(at(pl, "translation", w), w + ".placement.translation", 3);
      for (int i = 0; i < 9; ++i) om.placement.rotation[i] = int_in<int>(r[i], w + ".placement.rotation", -1, 1);
      for (int i = 0; i < 3; ++i) om.placement.translation[i] = int_in<int>(t[i], w + ".placement.translation", -(1 << 24), 1 << 24);
      for (int row = 0; row < 3; ++row) {  // a signed permutation: one ±1 per row and column
        int nr = 0, nc = 0;
        for (int k = 0; k < 3; ++k) { nr += om.placement.rotation[row * 3 + k] != 0; nc += om.placement.rotation[k * 3 + row] != 0; }
        if (nr != 1 || nc != 1) throw Bad(w + ".placement.rotation: not a signed permutation");
      }
      const json& c255 = array_of(at(jo, "colour255", w), w + ".colour255");
      for (const json& c : c255) om.colour255.push_back(vec_of(c, w + ".colour255"));
      // The position table: normal and exported colour of every LOD 0 position.
      const json& tab = array_of(at(jo, "lod0_voxels", w), w + ".lod0_voxels");
      if (tab.size() % 5) throw Bad(w + ".lod0_voxels: not x, y, z, normal, colour quintuples");
      std::map<uint64_t, std::pair<uint16_t, uint8_t>> table;
      for (size_t i = 0; i < tab.size(); i += 5) {
        const std::string wt = w + ".lod0_voxels";
        const int x = int_in<int>(tab[i], wt, -32768, 32767), y = int_in<int>(tab[i + 1], wt, -32768, 32767),
                  z = int_in<int>(tab[i + 2], wt, -32768, 32767);
        const auto code = int_in<uint16_t>(tab[i + 3], wt, 0, 2047);
        const auto colour = int_in<uint8_t>(tab[i + 4], wt, 0, 255);
        if (!table.emplace(key(x, y, z), std::pair{code, colour}).second) throw Bad(wt + ": a position listed twice");
      }
      core::Voxels& v = obj.lods[0].voxels;
      for (size_t i = 0; i < v.size(); ++i) {
        auto it = table.find(key(v.x[i], v.y[i], v.z[i]));
        if (it == table.end()) throw Bad(w + ".lod0_voxels: a position of LOD 0's walk is missing");
        v.normal[i] = it->second.first;
        v.colour[i] = it->second.second;
      }
      if (table.size() > v.size()) throw Bad(w + ".lod0_voxels: positions that LOD 0's walk never reaches");
    }
    m.objects.push_back(std::move(obj));
    meta.objects.push_back(std::move(om));
  }
  return meta;
}

// dump(1) with every array of plain numbers on one line: a diff-friendly file
// whose long tables (the shade rows, the position table) stay compact.
std::string layout(const json& j) {
  const std::string in = j.dump(1);
  std::string out;
  out.reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    out += in[i];
    if (in[i] == '"') {  // copy strings through, escapes included
      for (++i; i < in.size() && in[i] != '"'; ++i) {
        out += in[i];
        if (in[i] == '\\' && i + 1 < in.size()) out += in[++i];
      }
      if (i < in.size()) out += in[i];
    } else if (in[i] == '[') {
      const size_t close = in.find_first_of("[]{}\"", i + 1);
      if (close != std::string::npos && in[close] == ']') {
        for (size_t k = i + 1; k < close; ++k)
          if (in[k] != ' ' && in[k] != '\n') out += in[k];
        out += ']';
        i = close;
      }
    }
  }
  return out;
}

}  // namespace

core::Result<std::string> meta_json(const CvrMeta& meta) {
  const core::Model& m = meta.model;
  try {
    json j;
    j["schema"] = kMetaSchema;
    j["version"] = kMetaVersion;
    j["header"] = {{"version", finite(m.version)}, {"db_name", m.db_name}, {"palette_name", m.palette_name},
                   {"scene_name", m.scene_name}, {"first_index", m.first_index}, {"last_index", m.last_index},
                   {"declared_objects", m.declared_objects}, {"frames", m.frames}};
    j["palette_255"] = {m.palette[255][0], m.palette[255][1], m.palette[255][2]};
    std::vector<uint16_t> shade(m.shade.begin(), m.shade.end());
    j["shade"] = table(shade.data());
    j["material"] = m.material ? json{{"count", m.material->count}, {"unknown", m.material->unknown},
                                      {"table", table(m.material->table.data())}}
                               : json(nullptr);
    json objects = json::array();
    for (size_t o = 0; o < m.objects.size(); ++o) {
      const core::Object& obj = m.objects[o];
      const ObjectMeta& om = meta.objects.at(o);
      json jo = {{"name", obj.name}};
      if (obj.has_animation) {
        json fl = json::array(), lo = json::array(), mx = json::array();
        for (uint32_t f = 0; f < m.frames; ++f) {
          fl.push_back(obj.anim.flags.at(f));
          lo.push_back(floats(obj.anim.location.at(f)));
          mx.push_back(floats(obj.anim.matrix.at(f)));
        }
        jo["animation"] = {{"flags", fl}, {"location", lo}, {"matrix", mx}};
      } else {
        jo["animation"] = nullptr;
      }
      json lods = json::array();
      for (size_t l = 0; l < obj.lods.size(); ++l) lods.push_back(block_json(obj.lods[l], l == 0));
      jo["lods"] = lods;
      if (!obj.lods.empty()) {
        jo["node"] = om.node_name;
        jo["placement"] = {{"rotation", om.placement.rotation}, {"translation", om.placement.translation}};
        json c255 = json::array();
        for (const auto& p : om.colour255) c255.push_back(vec(p));
        jo["colour255"] = c255;
        const core::Voxels& v = obj.lods[0].voxels;
        std::map<uint64_t, size_t> first;  // table in position order, one row per position
        for (size_t i = 0; i < v.size(); ++i) first.emplace(key(v.x[i], v.y[i], v.z[i]), i);
        std::vector<int> tab;
        tab.reserve(first.size() * 5);
        for (const auto& [k, i] : first)
          tab.insert(tab.end(), {v.x[i], v.y[i], v.z[i], v.normal[i], v.colour[i]});
        jo["lod0_voxels"] = tab;
      }
      objects.push_back(std::move(jo));
    }
    j["objects"] = std::move(objects);
    return layout(j);
  } catch (const std::exception& e) {  // Bad (a non-finite float) or an out-of-range .at()
    return core::make_error(core::ErrorKind::format, e.what());
  }
}

core::Result<CvrMeta> parse_meta(const std::string& text, const std::string& label) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded())
    return core::make_error(core::ErrorKind::format, label, "the sidecar is not valid JSON");
  try {
    return parse(j);
  } catch (const std::exception& e) {
    return core::make_error(core::ErrorKind::format, label, e.what());
  }
}

}  // namespace cvrsplat::import
