#include "import/vox_import.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>

#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "import/normal_code.h"
#include "import/voxel_normals.h"

namespace cvrsplat::import {

const std::array<Rgb8, 256>& vox_default_palette() {
  // The spec's table, generated: 215 colours of the 6-level cube (R slowest,
  // B fastest, from 0xff down, black left out), then ramps of 10 for red,
  // green, blue and grey (ee dd bb aa 88 77 55 44 22 11).
  static const std::array<Rgb8, 256> table = [] {
    std::array<Rgb8, 256> t{};
    int i = 1;
    for (int r = 5; r >= 0; --r)
      for (int g = 5; g >= 0; --g)
        for (int b = 5; b >= 0; --b)
          if (r || g || b) t[i++] = Rgb8{uint8_t(r * 0x33), uint8_t(g * 0x33), uint8_t(b * 0x33)};
    const uint8_t ramp[10] = {0xee, 0xdd, 0xbb, 0xaa, 0x88, 0x77, 0x55, 0x44, 0x22, 0x11};
    for (int ch = 0; ch < 4; ++ch)
      for (uint8_t v : ramp)
        t[i++] = ch == 3 ? Rgb8{v, v, v} : Rgb8{uint8_t(ch == 0 ? v : 0), uint8_t(ch == 1 ? v : 0), uint8_t(ch == 2 ? v : 0)};
    return t;
  }();
  return table;
}

namespace {

class Reader {
 public:
  Reader(std::span<const uint8_t> b, size_t at, size_t end) : b_(b), at_(at), end_(end) {}
  bool ok() const { return ok_; }
  size_t at() const { return at_; }
  uint32_t u32() {
    if (!need(4)) return 0;
    uint32_t v = uint32_t(b_[at_]) | uint32_t(b_[at_ + 1]) << 8 | uint32_t(b_[at_ + 2]) << 16 | uint32_t(b_[at_ + 3]) << 24;
    at_ += 4;
    return v;
  }
  int32_t i32() { return int32_t(u32()); }
  std::string str() {
    const uint32_t n = u32();
    if (!need(n)) return {};
    std::string s(reinterpret_cast<const char*>(b_.data() + at_), n);
    at_ += n;
    return s;
  }
  std::map<std::string, std::string> dict() {
    std::map<std::string, std::string> d;
    const uint32_t n = u32();
    for (uint32_t i = 0; i < n && ok_; ++i) {
      std::string k = str();
      d[k] = str();
    }
    return d;
  }
  bool need(size_t n) {
    if (!ok_ || n > end_ - at_) ok_ = false;
    return ok_;
  }

 private:
  std::span<const uint8_t> b_;
  size_t at_, end_;
  bool ok_ = true;
};

struct Node {
  char kind = 0;  // 'T', 'G', 'S'
  std::vector<int> children;  // T: one child; G: children; S: model ids
  std::array<int, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<int, 3> translation{};
  std::string name;
};

// (c) ROTATION: row r has its non-zero in column idx[r], sign from bit 4+r.
std::array<int, 9> decode_rotation(int r) {
  const int i0 = r & 3, i1 = (r >> 2) & 3, i2 = 3 - i0 - i1;
  const int idx[3] = {i0, i1, i2};
  std::array<int, 9> m{};
  for (int row = 0; row < 3; ++row)
    if (idx[row] >= 0 && idx[row] < 3) m[row * 3 + idx[row]] = (r >> (4 + row)) & 1 ? -1 : 1;
  return m;
}

std::array<int, 9> mul(const std::array<int, 9>& a, const std::array<int, 9>& b) {
  std::array<int, 9> m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) m[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
  return m;
}
std::array<int, 3> apply(const std::array<int, 9>& m, const std::array<int, 3>& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

// Scene graph walk from the root transform: R = R_parent·R, t = R_parent·t + t_parent.
// Every way the walk could run away is an error (vox_import.h, the caps): a
// node on its own path (a cycle), more than kMaxVoxDepth levels, more than
// kMaxVoxNodeVisits visits (shared subtrees count once per use), more than
// kMaxVoxInstances shapes, or a translation beyond ±kMaxVoxTranslation.
class GraphWalk {
 public:
  GraphWalk(const std::map<int, Node>& nodes, const std::string& label, VoxScene& out)
      : nodes_(nodes), label_(label), out_(out) {}

  core::Status collect(int id, const std::array<int, 9>& r, const std::array<int64_t, 3>& t,
                 const std::string& name) {
    auto it = nodes_.find(id);
    if (it == nodes_.end()) return core::Ok{};  // a dangling reference draws nothing, as in MagicaVoxel
    if (std::find(path_.begin(), path_.end(), id) != path_.end())
      return fail(core::ErrorKind::format,
                  "node " + std::to_string(id) + " contains itself (a cycle in the scene graph)");
    if (path_.size() >= size_t(kMaxVoxDepth))
      return fail(core::ErrorKind::limit,
                  "the scene graph is deeper than " + std::to_string(kMaxVoxDepth) + " levels (the limit)");
    if (++visits_ > kMaxVoxNodeVisits)
      return fail(core::ErrorKind::limit, "the scene graph expands to more than " +
                                              std::to_string(kMaxVoxNodeVisits) +
                                              " node visits (the limit; shared nodes count once per use)");
    path_.push_back(id);
    core::Status s = visit(it->second, r, t, name);
    path_.pop_back();
    return s;
  }

 private:
  core::Status visit(const Node& n, const std::array<int, 9>& r, const std::array<int64_t, 3>& t,
               const std::string& name) {
    if (n.kind == 'T') {
      std::array<int64_t, 3> t2{};
      for (int a = 0; a < 3; ++a) {
        // |R| entries are 0 or ±1 and |translation| <= the cap, so no int64 overflow.
        t2[a] = t[a] + int64_t(r[a * 3]) * n.translation[0] + int64_t(r[a * 3 + 1]) * n.translation[1] +
                int64_t(r[a * 3 + 2]) * n.translation[2];
        if (t2[a] > kMaxVoxTranslation || t2[a] < -kMaxVoxTranslation)
          return fail(core::ErrorKind::limit, "node translation adds up to " + std::to_string(t2[a]) +
                                                  ", beyond ±" + std::to_string(kMaxVoxTranslation));
      }
      for (int c : n.children)
        if (core::Status s = collect(c, mul(r, n.rotation), t2, n.name.empty() ? name : n.name); !s) return s;
    } else if (n.kind == 'G') {
      for (int c : n.children)
        if (core::Status s = collect(c, r, t, name); !s) return s;
    } else if (n.kind == 'S') {
      for (int m : n.children) {
        if (out_.instances.size() >= size_t(kMaxVoxInstances))
          return fail(core::ErrorKind::limit,
                      "more than " + std::to_string(kMaxVoxInstances) + " shape instances (the limit)");
        out_.instances.push_back(VoxInstance{m, r, {int(t[0]), int(t[1]), int(t[2])}, name});
      }
    }
    return core::Ok{};
  }

  // make_error with the walk's chunk path (the context this wrapper adds).
  core::Error fail(core::ErrorKind kind, std::string message) const {
    return core::make_error(kind, label_, "nTRN/nGRP/nSHP", 0, std::move(message));
  }

  const std::map<int, Node>& nodes_;
  const std::string& label_;
  VoxScene& out_;
  std::vector<int> path_;  // node ids from the root to the current node
  uint64_t visits_ = 0;
};

// The box [lo, hi] of a model's voxels inside its SIZE (the rest are ignored);
// empty (lo > hi) without any.
struct VoxBox {
  std::array<int, 3> lo{256, 256, 256}, hi{-1, -1, -1};
  bool empty() const { return lo[0] > hi[0]; }
  uint64_t cells() const {
    return empty() ? 0 : uint64_t(hi[0] - lo[0] + 1) * uint64_t(hi[1] - lo[1] + 1) * uint64_t(hi[2] - lo[2] + 1);
  }
};

bool inside_size(const VoxModel& vm, const std::array<uint8_t, 4>& v) {
  return v[0] < vm.sx && v[1] < vm.sy && v[2] < vm.sz;
}

VoxBox voxel_box(const VoxModel& vm) {
  VoxBox b;
  for (const auto& v : vm.voxels) {
    if (!inside_size(vm, v)) continue;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min<int>(b.lo[a], v[a]);
      b.hi[a] = std::max<int>(b.hi[a], v[a]);
    }
  }
  return b;
}

struct ModelSurface {
  std::vector<SurfaceVoxel> voxels;
  std::vector<uint8_t> colour;  // .vox colour index of each surface voxel
};

ModelSurface model_surface(const VoxModel& vm, const VoxBox& box, int radius) {
  // The grid spans the voxels' box, not the declared SIZE: the cells around
  // the box are all empty and reach the outside, which is what the padding of
  // surface_voxels stands for, so the surface and its normals are the same as
  // over the whole SIZE (and in the same x-fastest order) at the cost of the
  // voxels actually present. Coordinates are shifted back to the model's own.
  ModelSurface out;
  if (box.empty()) return out;
  VoxelGrid grid{box.hi[0] - box.lo[0] + 1, box.hi[1] - box.lo[1] + 1, box.hi[2] - box.lo[2] + 1, {}};
  grid.filled.assign(size_t(grid.sx) * grid.sy * grid.sz, 0);
  std::vector<uint8_t> colour(grid.filled.size(), 0);
  for (const auto& v : vm.voxels) {
    if (!inside_size(vm, v)) continue;  // outside its SIZE: ignored
    const size_t i = (size_t(v[2] - box.lo[2]) * grid.sy + (v[1] - box.lo[1])) * grid.sx + (v[0] - box.lo[0]);
    grid.filled[i] = 1;
    colour[i] = v[3];
  }
  out.voxels = surface_voxels(grid, radius);
  for (SurfaceVoxel& s : out.voxels) {
    out.colour.push_back(colour[(size_t(s.z) * grid.sy + s.y) * grid.sx + s.x]);
    s.x += box.lo[0];
    s.y += box.lo[1];
    s.z += box.lo[2];
  }
  return out;
}

}  // namespace

core::Result<VoxScene> parse_vox(std::span<const uint8_t> bytes, const std::string& label) {
  Reader r(bytes, 0, bytes.size());
  if (!r.need(8) || std::memcmp(bytes.data(), "VOX ", 4) != 0)
    return core::make_error(core::ErrorKind::format, label, "expected the magic 'VOX '");
  r.u32();
  VoxScene scene;
  scene.version = r.i32();
  if (scene.version != 150 && scene.version != 200)
    return core::make_error(core::ErrorKind::format, label, {}, 4,
                            "unsupported .vox version " + std::to_string(scene.version) + " (150 or 200)");
  if (!r.need(12) || std::memcmp(bytes.data() + 8, "MAIN", 4) != 0)
    return core::make_error(core::ErrorKind::format, label, {}, 8, "expected the MAIN chunk");
  r.u32();
  const uint32_t main_n = r.u32(), main_m = r.u32();
  size_t at = 20 + size_t(main_n);
  const size_t end = std::min(bytes.size(), at + size_t(main_m));
  std::map<int, Node> nodes;
  bool pending_size = false;
  VoxModel cur;
  scene.palette = vox_default_palette();
  while (at + 12 <= end) {
    const std::string id(reinterpret_cast<const char*>(bytes.data() + at), 4);
    Reader h(bytes, at + 4, end);
    const uint32_t n = h.u32(), m = h.u32();
    const size_t content = at + 12;
    if (size_t(n) > end - content || size_t(m) > end - content - n)
      return core::make_error(core::ErrorKind::format, label, id, at, "chunk runs past MAIN");
    Reader c(bytes, content, content + n);
    if (id == "SIZE") {
      cur = VoxModel{};
      cur.sx = c.i32(); cur.sy = c.i32(); cur.sz = c.i32();
      if (!c.ok() || cur.sx <= 0 || cur.sy <= 0 || cur.sz <= 0 || cur.sx > 2048 || cur.sy > 2048 || cur.sz > 2048)
        return core::make_error(core::ErrorKind::format, label, id, at, "bad model size");
      pending_size = true;
    } else if (id == "XYZI") {
      if (!pending_size)
        return core::make_error(core::ErrorKind::format, label, id, at, "XYZI without a SIZE before it");
      const uint32_t count = c.u32();
      if (!c.ok() || count > (n - 4) / 4)
        return core::make_error(core::ErrorKind::format, label, id, at, "voxel count exceeds the chunk");
      cur.voxels.resize(count);
      if (count > 0)  // an empty model has no data() to copy into
        std::memcpy(cur.voxels.data(), bytes.data() + content + 4, size_t(count) * 4);
      scene.models.push_back(std::move(cur));
      pending_size = false;
    } else if (id == "RGBA") {
      if (n < 1024)
        return core::make_error(core::ErrorKind::format, label, id, at, "palette shorter than 1024 bytes");
      for (int i = 0; i < 255; ++i)  // colour i → palette index i+1 (spec §7)
        scene.palette[i + 1] = Rgb8{bytes[content + 4 * i], bytes[content + 4 * i + 1], bytes[content + 4 * i + 2]};
      scene.has_rgba = true;
    } else if (id == "nTRN" || id == "nGRP" || id == "nSHP") {
      Node node;
      node.kind = id[1];
      const int nid = c.i32();
      auto attrs = c.dict();
      node.name = attrs["_name"];
      if (node.kind == 'T') {
        node.children.push_back(c.i32());
        c.i32(); c.i32();  // reserved, layer
        const uint32_t frames = c.u32();
        if (c.ok() && frames > 0) {
          auto f = c.dict();
          if (!f["_r"].empty()) node.rotation = decode_rotation(std::atoi(f["_r"].c_str()));
          std::istringstream ts(f["_t"]);
          long long t[3] = {0, 0, 0};  // wider than int: a value near ±2^31 must not wrap
          ts >> t[0] >> t[1] >> t[2];
          for (int a = 0; a < 3; ++a) {
            if (t[a] > kMaxVoxTranslation || t[a] < -kMaxVoxTranslation)
              return core::make_error(
                  core::ErrorKind::limit, label, id, at,
                  "translation \"" + f["_t"] + "\" is beyond ±" + std::to_string(kMaxVoxTranslation));
            node.translation[a] = int(t[a]);
          }
        }
      } else if (node.kind == 'G') {
        const uint32_t k = c.u32();
        for (uint32_t i = 0; i < k && c.ok(); ++i) node.children.push_back(c.i32());
      } else {
        const uint32_t k = c.u32();
        for (uint32_t i = 0; i < k && c.ok(); ++i) { node.children.push_back(c.i32()); c.dict(); }
      }
      if (!c.ok())
        return core::make_error(core::ErrorKind::format, label, id, at,
                                "scene-graph node runs past its chunk");
      nodes[nid] = std::move(node);
    }
    // Anything else (PACK, MATL, MATT, LAYR, rOBJ, rCAM, NOTE, IMAP, ...) is skipped by size.
    at = content + n + m;
  }
  if (scene.models.empty())
    return core::make_error(core::ErrorKind::format, label, "MAIN", 0, "no SIZE/XYZI model");
  if (nodes.count(0))
    CVRSPLAT_RETURN_IF_ERROR(
        GraphWalk(nodes, label, scene).collect(0, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}, {}));
  if (scene.instances.empty() && scene.models.size() > size_t(kMaxVoxInstances))
    return core::make_error(core::ErrorKind::limit, label, "MAIN", 0,
                            std::to_string(scene.models.size()) + " models: at most " +
                                std::to_string(kMaxVoxInstances) + " (the instance limit)");
  if (scene.instances.empty())
    for (size_t i = 0; i < scene.models.size(); ++i) scene.instances.push_back(VoxInstance{int(i), {1, 0, 0, 0, 1, 0, 0, 0, 1}, {}, {}});
  for (const VoxInstance& in : scene.instances)
    if (in.model < 0 || size_t(in.model) >= scene.models.size())
      return core::make_error(core::ErrorKind::format, label, "nSHP", 0,
                              "shape refers to model " + std::to_string(in.model) + " which does not exist");
  return scene;
}

core::Result<core::Model> model_from_vox(const VoxScene& scene, const VoxImportOptions& opt) {
  struct Placed { std::vector<std::array<int, 3>> pos; std::vector<core::Vec3f> normal; std::vector<uint8_t> colour; std::string name; };
  std::vector<Placed> placed;
  std::vector<std::optional<ModelSurface>> surfaces(scene.models.size());
  int quarter = ((opt.rotate % 4) + 4) % 4;
  // .vox world (x, y, z) → c = (x, −y, z), then the quarter turns (see the header).
  auto to_c = [&](double x, double y, double z) {
    double c0 = x, c1 = -y;
    for (int q = 0; q < quarter; ++q) { const double t = c0; c0 = -c1; c1 = t; }
    return std::array<double, 3>{c0, c1, z};
  };
  // The caps (vox_import.h) are checked before the work they bound: the grid
  // cells of every model in use, then the voxels all instances place.
  if (scene.instances.size() > size_t(kMaxVoxInstances))
    return core::make_error(core::ErrorKind::limit, std::to_string(scene.instances.size()) +
                                                        " shape instances: at most " +
                                                        std::to_string(kMaxVoxInstances));
  std::vector<VoxBox> boxes(scene.models.size());
  std::vector<bool> used(scene.models.size(), false);
  uint64_t cells = 0;
  for (const VoxInstance& in : scene.instances) {
    if (used[in.model]) continue;
    used[in.model] = true;
    boxes[in.model] = voxel_box(scene.models[in.model]);
    cells += boxes[in.model].cells();
  }
  if (cells > kMaxVoxCells)
    return core::make_error(core::ErrorKind::limit, "the models' voxels span " + std::to_string(cells) +
                                                        " grid cells: at most " +
                                                        std::to_string(kMaxVoxCells) + " (the limit)");
  uint64_t placed_voxels = 0;
  for (const VoxInstance& in : scene.instances) {
    auto& surface = surfaces[in.model];  // instances of one model share its surface
    if (!surface) surface = model_surface(scene.models[in.model], boxes[in.model], opt.normal_radius);
    placed_voxels += surface->voxels.size();
  }
  if (placed_voxels > kMaxVoxVoxels)
    return core::make_error(core::ErrorKind::limit, "the instances place " + std::to_string(placed_voxels) +
                                                        " surface voxels: at most " +
                                                        std::to_string(kMaxVoxVoxels) + " (the limit)");
  int lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (size_t k = 0; k < scene.instances.size(); ++k) {
    const VoxInstance& in = scene.instances[k];
    const VoxModel& vm = scene.models[in.model];
    const auto& surface = surfaces[in.model];
    Placed p;
    p.name = in.name.empty() ? opt.name + "_" + std::to_string(k) : in.name;
    const std::array<int, 3> centre{vm.sx / 2, vm.sy / 2, vm.sz / 2};
    for (size_t i = 0; i < surface->voxels.size(); ++i) {
      const SurfaceVoxel& s = surface->voxels[i];
      const auto w = apply(in.rotation, {s.x - centre[0], s.y - centre[1], s.z - centre[2]});
      const auto c = to_c(w[0] + in.translation[0], w[1] + in.translation[1], w[2] + in.translation[2]);
      const std::array<int, 3> ci{int(c[0]), int(c[1]), int(c[2])};
      for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], ci[a]); hi[a] = std::max(hi[a], ci[a]); }
      p.pos.push_back(ci);
      const auto& R = in.rotation;
      const core::Vec3f& n = s.normal;
      const auto nc = to_c(R[0] * n[0] + R[1] * n[1] + R[2] * n[2], R[3] * n[0] + R[4] * n[1] + R[5] * n[2],
                           R[6] * n[0] + R[7] * n[1] + R[8] * n[2]);
      p.normal.push_back(core::Vec3f{float(nc[0]), float(nc[1]), float(nc[2])});
      p.colour.push_back(surface->colour[i]);
    }
    placed.push_back(std::move(p));
  }
  if (lo[0] > hi[0]) return core::make_error(core::ErrorKind::format, "the .vox file holds no voxels");
  // Centre c0/c1 (min = −floor(extent/2)), stand on c2 = 0.
  int shift[3];
  int max_extent = 1;
  for (int a = 0; a < 3; ++a) {
    const int extent = hi[a] - lo[a] + 1;
    max_extent = std::max(max_extent, extent);
    shift[a] = a < 2 ? -(extent / 2) - lo[a] : -lo[a];
    if (extent > 32767 || hi[a] + shift[a] > 32767 || lo[a] + shift[a] < -32768)
      return core::make_error(core::ErrorKind::limit, "the scene does not fit int16 voxel coordinates");
  }

  core::Model model;
  model.version = 10.1f;
  model.db_name = model.palette_name = model.scene_name = opt.name;
  std::array<uint32_t, 256> weight{};
  for (const Placed& p : placed) for (uint8_t c : p.colour) ++weight[c];
  const auto mat = build_shading(scene.palette, weight, opt.material, model);
  const float upp = opt.units_per_voxel > 0 ? opt.units_per_voxel : 200.f / float(max_extent);
  model.frames = 1;
  // A model's normals repeat (flat faces share one), so each distinct normal
  // (by its bits) is encoded once.
  std::map<std::array<uint32_t, 3>, uint16_t> codes;
  auto code_of = [&](const core::Vec3f& n) {
    std::array<uint32_t, 3> bits;
    std::memcpy(bits.data(), n.data(), sizeof bits);
    auto [it, fresh] = codes.try_emplace(bits, 0);
    if (fresh) it->second = encode_normal(n);
    return it->second;
  };
  for (const Placed& p : placed) {
    core::Object obj;
    obj.name = p.name;
    core::LodBlock lod;
    lod.units_per_voxel = upp;
    lod.voxels.reserve(p.pos.size());
    for (size_t i = 0; i < p.pos.size(); ++i) {
      lod.voxels.x.push_back(int16_t(p.pos[i][0] + shift[0]));
      lod.voxels.y.push_back(int16_t(p.pos[i][1] + shift[1]));
      lod.voxels.z.push_back(int16_t(p.pos[i][2] + shift[2]));
      lod.voxels.normal.push_back(code_of(p.normal[i]));
      lod.voxels.colour.push_back(mat[p.colour[i]]);
    }
    if (lod.voxels.size() > 0) obj.lods.push_back(std::move(lod));
    obj.has_animation = true;
    obj.anim.flags = {0};
    obj.anim.location = {core::Vec3f{0, 0, 0}};
    obj.anim.matrix = {core::Mat3f{1, 0, 0, 0, 1, 0, 0, 0, 1}};
    model.objects.push_back(std::move(obj));
  }
  model.declared_objects = uint32_t(model.objects.size());
  core::add_lod_chain(model, opt.lods);
  return model;
}

core::Result<core::Model> vox_model(std::span<const uint8_t> bytes, const std::string& label,
                                    const VoxImportOptions& options) {
  CVRSPLAT_TRY(scene, parse_vox(bytes, label));
  auto model = model_from_vox(scene, options);
  if (!model) { core::Error e = model.error(); e.file = label; return e; }
  return model;
}

core::Result<core::Model> load_vox(const std::string& path, const VoxImportOptions& options) {
  CVRSPLAT_TRY(bytes, core::read_file_bytes(path));
  return vox_model(bytes, core::input_label(path), options);  // "<stdin>" for "-"
}

}  // namespace cvrsplat::import
