#include "import/vox_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <utility>

#include "import/vox_import.h"

namespace cvrsplat::import {
namespace {

using Dict = std::vector<std::pair<std::string, std::string>>;

// Little-endian chunk writer for the .vox layout (ephtracy/voxel-model spec):
// id, content bytes N, children bytes M, content.
struct VoxSink {
  std::vector<uint8_t> b;
  void u32(uint32_t v) { for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i))); }
  void i32(int32_t v) { u32(uint32_t(v)); }
  void str(const std::string& s) { u32(uint32_t(s.size())); b.insert(b.end(), s.begin(), s.end()); }
  void dict(const Dict& d) {
    u32(uint32_t(d.size()));
    for (const auto& [k, v] : d) { str(k); str(v); }
  }
  size_t begin(const char* id) {  // returns the chunk's start; end() fills N
    b.insert(b.end(), id, id + 4);
    u32(0);
    u32(0);
    return b.size() - 12;
  }
  void end(size_t at) {
    const uint32_t n = uint32_t(b.size() - at - 12);
    for (int i = 0; i < 4; ++i) b[at + 4 + i] = uint8_t(n >> (8 * i));
  }
};

struct Node {
  char kind;  // 'T', 'G', 'S'
  Dict attrs;
  std::vector<int> children;  // T: one; G: many; S: one model id
  std::array<int, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<int, 3> translation{};
};

// The _r byte (spec: bits 0–1 column of row 0's non-zero, bits 2–3 of row
// 1's, bits 4–6 the signs of rows 0–2); the inverse of vox_import's decoding.
int rotation_byte(const std::array<int, 9>& r) {
  int col[3] = {0, 0, 0}, bits = 0;
  for (int row = 0; row < 3; ++row)
    for (int c = 0; c < 3; ++c)
      if (r[row * 3 + c] != 0) {
        col[row] = c;
        if (r[row * 3 + c] < 0) bits |= 1 << (4 + row);
      }
  return col[0] | col[1] << 2 | bits;
}

// The signed permutation nearest A (greedy on |a_ij|): .vox rotations are only these.
std::array<int, 9> nearest_permutation(const std::array<double, 9>& a) {
  std::array<int, 9> r{};
  bool row_used[3] = {}, col_used[3] = {};
  for (int k = 0; k < 3; ++k) {
    int bi = -1, bj = -1;
    double best = -1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (!row_used[i] && !col_used[j] && std::fabs(a[i * 3 + j]) > best) { best = std::fabs(a[i * 3 + j]); bi = i; bj = j; }
    row_used[bi] = col_used[bj] = true;
    r[bi * 3 + bj] = a[bi * 3 + bj] < 0 ? -1 : 1;
  }
  return r;
}

std::array<int, 3> rotate_point(const std::array<int, 9>& m, const std::array<int, 3>& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

std::string vec_text(const std::array<int, 3>& v) {
  return std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]);
}

uint64_t key(int x, int y, int z) {
  return uint64_t(uint16_t(x)) << 32 | uint64_t(uint16_t(y)) << 16 | uint16_t(z);
}

// Frame-0 placement in .vox axes: with S = diag(1, −1, 1) (p = S·c), the
// object's point p is at S·M·S·p + S·L/upp (cvr-format §1.4: p_scene = L + M·upp·v).
core::Result<Placement> placement_of(const core::Object& obj) {
  Placement pl;
  if (!obj.has_animation || obj.anim.matrix.empty()) return pl;
  const core::Mat3f& m = obj.anim.matrix[0];
  const int s[3] = {1, -1, 1};
  std::array<double, 9> a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i * 3 + j] = double(s[i]) * m[i * 3 + j] * s[j];
  pl.rotation = nearest_permutation(a);
  const float upp = obj.lods[0].units_per_voxel;
  for (int i = 0; i < 3; ++i) {
    const double t = upp > 0 ? double(s[i]) * obj.anim.location[0][i] / upp : 0.0;
    if (!std::isfinite(t) || std::fabs(t) > double(1 << 24))
      return core::make_error(core::ErrorKind::limit, {}, "OBJECT_CONTAINER/" + obj.name, 0,
                              "frame-0 location beyond 2^24 voxels");
    pl.translation[i] = int(std::lround(t));
  }
  return pl;
}

}  // namespace

std::string meta_path_for(const std::string& vox_path) {
  std::filesystem::path p(vox_path);
  p.replace_extension(".cvrmeta.json");
  return p.string();
}

core::Result<VoxExport> export_vox(const core::Model& model) {
  VoxExport out;
  out.meta.model = model;
  std::vector<VoxModel> models;
  std::vector<Node> nodes(2);
  nodes[0].kind = 'T';  // root transform → root group
  nodes[0].children = {1};
  nodes[1].kind = 'G';
  int hidden_group = -1;
  std::map<std::string, int> name_uses;

  for (size_t o = 0; o < model.objects.size(); ++o) {
    const core::Object& obj = model.objects[o];
    ObjectMeta om;
    if (obj.lods.empty()) {
      out.meta.objects.push_back(std::move(om));
      continue;
    }
    const std::string where = "OBJECT_CONTAINER[" + std::to_string(o) + "]";
    auto pl = placement_of(obj);
    if (!pl) { pl.error().chunk_path = where; return pl.error(); }
    om.placement = *pl;
    const int uses = name_uses[obj.name]++;
    om.node_name = uses ? obj.name + "#" + std::to_string(uses) : obj.name;

    // Distinct LOD 0 positions in .vox axes with their .vox colour index.
    const core::Voxels& v = obj.lods[0].voxels;
    std::map<uint64_t, size_t> first;
    std::vector<std::pair<std::array<int, 3>, uint8_t>> points;
    for (size_t i = 0; i < v.size(); ++i) {
      auto [it, fresh] = first.emplace(key(v.x[i], v.y[i], v.z[i]), i);
      if (!fresh) {
        if (v.normal[it->second] != v.normal[i] || v.colour[it->second] != v.colour[i])
          return core::make_error(core::ErrorKind::format, {}, where, 0,
                                  "a repeated LOD 0 position with another normal or colour");
        continue;
      }
      uint8_t index = uint8_t(v.colour[i] + 1);
      if (v.colour[i] == 255) { index = 255; om.colour255.push_back(core::Vec3s{v.x[i], v.y[i], v.z[i]}); }
      points.push_back({{v.x[i], -v.y[i], v.z[i]}, index});
    }
    std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX};
    for (const auto& [p, c] : points)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]);
    // Tiles of 256 per axis from the minimum corner; each tile is tight around its voxels.
    struct Tile { std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{INT32_MIN, INT32_MIN, INT32_MIN}; std::vector<size_t> members; };
    std::map<std::array<int, 3>, Tile> tiles;
    for (size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i].first;
      Tile& t = tiles[{(p[0] - lo[0]) / 256, (p[1] - lo[1]) / 256, (p[2] - lo[2]) / 256}];
      for (int a = 0; a < 3; ++a) { t.lo[a] = std::min(t.lo[a], p[a]); t.hi[a] = std::max(t.hi[a], p[a]); }
      t.members.push_back(i);
    }
    // One tile: the object's node holds the model. Several: node → group → a node per tile.
    Node object_node{'T', {{"_name", om.node_name}}, {}, om.placement.rotation, om.placement.translation};
    const int object_id = int(nodes.size());
    nodes.push_back(object_node);
    int tile_parent = object_id;
    if (tiles.size() > 1) {
      nodes[object_id].children = {int(nodes.size())};
      nodes.push_back(Node{'G', {}, {}, {}, {}});
      tile_parent = int(nodes.size()) - 1;
    }
    for (const auto& [index, t] : tiles) {
      VoxModel vm;
      vm.sx = t.hi[0] - t.lo[0] + 1;
      vm.sy = t.hi[1] - t.lo[1] + 1;
      vm.sz = t.hi[2] - t.lo[2] + 1;
      for (size_t i : t.members) {
        const auto& [p, c] = points[i];
        vm.voxels.push_back({uint8_t(p[0] - t.lo[0]), uint8_t(p[1] - t.lo[1]), uint8_t(p[2] - t.lo[2]), c});
      }
      // The spec places a model by its centre floor(size / 2): world = R·(v − centre) + t.
      const std::array<int, 3> centre{t.lo[0] + vm.sx / 2, t.lo[1] + vm.sy / 2, t.lo[2] + vm.sz / 2};
      const int shape = int(nodes.size());
      nodes.push_back(Node{'S', {}, {int(models.size())}, {}, {}});
      models.push_back(std::move(vm));
      if (tiles.size() == 1) {
        const auto rc = rotate_point(om.placement.rotation, centre);
        for (int a = 0; a < 3; ++a) nodes[object_id].translation[a] += rc[a];
        nodes[object_id].children = {shape};
      } else {
        nodes[tile_parent].children.push_back(int(nodes.size()));
        nodes.push_back(Node{'T', {}, {shape}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, centre});
      }
    }
    const bool hidden = obj.has_animation && !obj.anim.flags.empty() && (obj.anim.flags[0] & 0x80);
    if (hidden) {
      if (hidden_group < 0) {
        nodes[1].children.push_back(int(nodes.size()));
        nodes.push_back(Node{'T', {{"_name", "hidden in frame 0"}, {"_hidden", "1"}}, {int(nodes.size()) + 1}, {}, {}});
        nodes.back().rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        hidden_group = int(nodes.size());
        nodes.push_back(Node{'G', {{"_hidden", "1"}}, {}, {}, {}});
      }
      nodes[hidden_group].children.push_back(object_id);
    } else {
      nodes[1].children.push_back(object_id);
    }
    out.meta.objects.push_back(std::move(om));
  }
  nodes[0].rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (models.empty())
    return core::make_error(core::ErrorKind::format,
                            "no object has geometry: a .vox needs at least one model");

  VoxSink s;
  s.b.insert(s.b.end(), {'V', 'O', 'X', ' '});
  s.i32(200);
  const size_t main = s.begin("MAIN");
  for (const VoxModel& vm : models) {
    const size_t size = s.begin("SIZE");
    s.i32(vm.sx); s.i32(vm.sy); s.i32(vm.sz);
    s.end(size);
    const size_t xyzi = s.begin("XYZI");
    s.u32(uint32_t(vm.voxels.size()));
    for (const auto& q : vm.voxels) s.b.insert(s.b.end(), q.begin(), q.end());
    s.end(xyzi);
  }
  for (size_t id = 0; id < nodes.size(); ++id) {
    const Node& n = nodes[id];
    if (n.kind == 'T') {
      const size_t at = s.begin("nTRN");
      s.i32(int(id));
      s.dict(n.attrs);
      s.i32(n.children.at(0));
      s.i32(-1);               // reserved
      s.i32(id == 0 ? -1 : 0);  // layer
      s.u32(1);                // frames
      s.dict({{"_r", std::to_string(rotation_byte(n.rotation))}, {"_t", vec_text(n.translation)}});
      s.end(at);
    } else if (n.kind == 'G') {
      const size_t at = s.begin("nGRP");
      s.i32(int(id));
      s.dict(n.attrs);
      s.u32(uint32_t(n.children.size()));
      for (int c : n.children) s.i32(c);
      s.end(at);
    } else {
      const size_t at = s.begin("nSHP");
      s.i32(int(id));
      s.dict(n.attrs);
      s.u32(1);
      s.i32(n.children.at(0));
      s.dict({});
      s.end(at);
    }
  }
  const size_t rgba = s.begin("RGBA");  // entry i = palette index i + 1 = colour i
  for (const auto& c : model.palette) { s.b.insert(s.b.end(), c.begin(), c.end()); s.b.push_back(255); }
  s.end(rgba);
  // MAIN has no content; its children size is everything after its header.
  const uint32_t children = uint32_t(s.b.size() - main - 12);
  for (int i = 0; i < 4; ++i) s.b[main + 8 + i] = uint8_t(children >> (8 * i));
  out.vox = std::move(s.b);
  out.models = models.size();
  return out;
}

}  // namespace cvrsplat::import
