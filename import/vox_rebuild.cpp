#include "import/vox_rebuild.h"

#include <algorithm>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "core/cvr_write.h"
#include "import/normal_code.h"
#include "import/voxel_normals.h"

namespace cvrsplat::import {
namespace {

using core::Vec3s;

uint64_t key(int x, int y, int z) {
  return uint64_t(uint16_t(x)) << 32 | uint64_t(uint16_t(y)) << 16 | uint16_t(z);
}
Vec3s unkey(uint64_t k) { return {int16_t(uint16_t(k >> 32)), int16_t(uint16_t(k >> 16)), int16_t(uint16_t(k))}; }

using Placed = std::map<uint64_t, uint8_t>;  // object-local position → colour

struct Original {
  uint16_t normal;
  uint8_t colour;
};

// Appends voxels to a block as jump groups, each group's origin its minimum
// corner (as chain_block does), and tracks +0x26.
struct BlockBuilder {
  core::LodBlock out;
  uint32_t stop = 0;
  uint32_t first = 0;
  void voxel(const Vec3s& p, uint16_t normal, uint8_t colour, uint8_t dir) {
    out.voxels.x.push_back(p[0]);
    out.voxels.y.push_back(p[1]);
    out.voxels.z.push_back(p[2]);
    out.voxels.normal.push_back(normal);
    out.voxels.colour.push_back(colour);
    out.voxels.dir.push_back(dir);
  }
  void close(const Vec3s& start) {
    core::Chain c;
    c.first = first;
    c.count = uint32_t(out.voxels.size()) - first;
    if (c.count == 0) return;
    c.entries = c.count + stop;
    c.start = start;
    int lo[3] = {32767, 32767, 32767}, hi[3] = {-32768, -32768, -32768};
    for (uint32_t k = c.first; k < c.first + c.count; ++k) {
      const int p[3] = {out.voxels.x[k], out.voxels.y[k], out.voxels.z[k]};
      for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], p[a]); hi[a] = std::max(hi[a], p[a]); }
    }
    for (int a = 0; a < 3; ++a) {
      c.origin[a] = int16_t(lo[a]);
      c.bbox_extent[a] = int16_t(hi[a] - lo[a] + 1);
    }
    out.chains.push_back(c);
    first = uint32_t(out.voxels.size());
  }
};

// The importer's normal for each new position, over the grid of all placed voxels.
core::Result<std::unordered_map<uint64_t, uint16_t>> new_normals(const Placed& placed,
                                                                 const std::vector<uint64_t>& fresh,
                                                                 const std::unordered_map<uint64_t, Original>& orig) {
  int lo[3] = {32767, 32767, 32767}, hi[3] = {-32768, -32768, -32768};
  for (const auto& [k, c] : placed) {
    const Vec3s p = unkey(k);
    for (int a = 0; a < 3; ++a) { lo[a] = std::min<int>(lo[a], p[a]); hi[a] = std::max<int>(hi[a], p[a]); }
  }
  VoxelGrid grid{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1, {}};
  const uint64_t cells = uint64_t(grid.sx) * uint64_t(grid.sy) * uint64_t(grid.sz);
  if (cells > kMaxEditCells)
    return core::make_error(core::ErrorKind::limit, "the edited object spans " + std::to_string(cells) +
                                                        " cells (at most " + std::to_string(kMaxEditCells) +
                                                        ")");
  grid.filled.assign(size_t(cells), 0);
  for (const auto& [k, c] : placed) {
    const Vec3s p = unkey(k);
    grid.filled[(size_t(p[2] - lo[2]) * grid.sy + size_t(p[1] - lo[1])) * grid.sx + size_t(p[0] - lo[0])] = 1;
  }
  std::unordered_set<uint64_t> wanted(fresh.begin(), fresh.end());
  std::unordered_map<uint64_t, uint16_t> out;
  for (const SurfaceVoxel& s : surface_voxels(grid)) {
    const uint64_t k = key(s.x + lo[0], s.y + lo[1], s.z + lo[2]);
    if (wanted.count(k)) out[k] = encode_normal(s.normal);
  }
  // A new cell with every 6-neighbour filled is no surface voxel: it takes a
  // kept neighbour's code, else the pole's.
  static const int six[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (uint64_t k : fresh) {
    if (out.count(k)) continue;
    const Vec3s p = unkey(k);
    uint16_t code = encode_normal(core::Vec3f{0, 0, 1});
    for (const auto& d : six)
      if (auto it = orig.find(key(p[0] + d[0], p[1] + d[1], p[2] + d[2])); it != orig.end()) { code = it->second.normal; break; }
    out[k] = code;
  }
  return out;
}

// LOD 0 after an edit of its positions (see the header).
core::Result<core::LodBlock> edit_block(const core::LodBlock& b0, const Placed& placed,
                                        const std::unordered_map<uint64_t, Original>& orig) {
  BlockBuilder bb;
  bb.stop = (b0.flags & core::kFlagStop) ? 1 : 0;
  bb.out.units_per_voxel = b0.units_per_voxel;
  const size_t drawn = b0.jump_groups() ? b0.chains_drawn_by_engine() : 1;
  const auto& steps = core::direction_steps();
  const core::Voxels& v = b0.voxels;
  auto runs_of = [&](size_t from, size_t to) {
    for (size_t ci = from; ci < to; ++ci) {
      const core::Chain& c = b0.chains[ci];
      Vec3s start{};
      bool open = false;
      for (uint32_t k = c.first; k < c.first + c.count; ++k) {
        auto it = placed.find(key(v.x[k], v.y[k], v.z[k]));
        if (it == placed.end()) {
          if (open) bb.close(start);
          open = false;
          continue;
        }
        if (!open) {  // one step back along its own step: the walk's previous position
          const core::Step s = steps[v.dir[k]];
          start = Vec3s{int16_t(v.x[k] - s.dx), int16_t(v.y[k] - s.dy), int16_t(v.z[k] - s.dz)};
          open = true;
        }
        bb.voxel({v.x[k], v.y[k], v.z[k]}, v.normal[k], it->second, v.dir[k]);
      }
      if (open) bb.close(start);
    }
  };
  runs_of(0, std::min(drawn, b0.chains.size()));

  std::vector<uint64_t> fresh;
  for (const auto& [k, c] : placed)
    if (!orig.count(k)) fresh.push_back(k);
  if (!fresh.empty()) {
    CVRSPLAT_TRY(normals, new_normals(placed, fresh, orig));
    core::LodBlock added;
    added.units_per_voxel = b0.units_per_voxel;
    for (uint64_t k : fresh) {
      const Vec3s p = unkey(k);
      added.voxels.x.push_back(p[0]);
      added.voxels.y.push_back(p[1]);
      added.voxels.z.push_back(p[2]);
      added.voxels.normal.push_back(normals.at(k));
      added.voxels.colour.push_back(placed.at(k));
    }
    CVRSPLAT_TRY(walks, core::chain_block(added, bb.stop != 0));
    for (const core::Chain& c : walks.chains) {
      for (uint32_t k = c.first; k < c.first + c.count; ++k) {
        const core::Voxels& w = walks.voxels;
        bb.voxel({w.x[k], w.y[k], w.z[k]}, w.normal[k], w.colour[k], w.dir[k]);
      }
      bb.close(c.start);
    }
  }
  // engine-details §7: groups are drawn while the entries before them stay
  // below +0x26, so declaring the drawn ones' entries draws exactly those.
  uint32_t declared = 0;
  for (const core::Chain& c : bb.out.chains) declared += c.entries;
  runs_of(std::min(drawn, b0.chains.size()), b0.chains.size());

  core::LodBlock& out = bb.out;
  if (out.voxels.size() == 0) return out;
  out.flags = core::kFlagJumpGroups | (bb.stop ? core::kFlagStop : 0);
  out.declared_count = declared;
  out.start = out.chains[0].start;
  for (int a = 0; a < 3; ++a) {
    const auto& axis = a == 0 ? out.voxels.x : a == 1 ? out.voxels.y : out.voxels.z;
    const auto [mn, mx] = std::minmax_element(axis.begin(), axis.end());
    out.bbox_min[a] = *mn;
    out.bbox_extent[a] = int16_t(*mx - *mn + 1);
  }
  return out;
}

// Coarser LODs follow a colour only where LOD 0 recoloured all of it alike.
std::array<uint8_t, 256> colour_map(const std::unordered_map<uint64_t, Original>& orig, const Placed& placed) {
  std::array<int, 256> target;
  target.fill(-1);  // -1 unseen, -2 not one consistent new colour
  for (const auto& [k, o] : orig) {
    auto it = placed.find(k);
    const int now = it == placed.end() ? -2 : it->second;
    int& t = target[o.colour];
    t = t == -1 ? now : t == now ? t : -2;
  }
  std::array<uint8_t, 256> map;
  for (int c = 0; c < 256; ++c) map[c] = target[c] >= 0 ? uint8_t(target[c]) : uint8_t(c);
  return map;
}

}  // namespace

core::Result<core::Model> rebuild_from_vox(const VoxScene& scene, const CvrMeta& meta) {
  if (!scene.has_rgba)
    return core::make_error(core::ErrorKind::not_found, {}, "RGBA", 0,
                            "the .vox has no palette (RGBA chunk) to take the colours from");
  if (meta.objects.size() != meta.model.objects.size())
    return core::make_error(core::ErrorKind::format, "sidecar objects and their metadata differ in number");
  core::Model model = meta.model;
  for (int c = 0; c < 255; ++c) model.palette[c] = scene.palette[c + 1];  // .vox index c + 1 = colour c

  std::map<std::string, size_t> by_node;
  for (size_t o = 0; o < model.objects.size(); ++o)
    if (!model.objects[o].lods.empty()) by_node.emplace(meta.objects[o].node_name, o);
  std::vector<Placed> placed(model.objects.size());
  size_t total = 0;
  for (const VoxInstance& in : scene.instances) {
    auto it = by_node.find(in.name);
    if (it == by_node.end())
      return core::make_error(core::ErrorKind::not_found, {}, "nTRN", 0,
                              "model under node \"" + in.name + "\": no object of the sidecar has that node name");
    const size_t o = it->second;
    const Placement& pl = meta.objects[o].placement;
    const VoxModel& vm = scene.models.at(size_t(in.model));
    total += vm.voxels.size();
    if (total > kMaxRebuildVoxels)
      return core::make_error(core::ErrorKind::limit, {}, "XYZI", 0,
                              "the scene places more than " + std::to_string(kMaxRebuildVoxels) + " voxels");
    std::unordered_set<uint64_t> c255;
    for (const Vec3s& p : meta.objects[o].colour255) c255.insert(key(p[0], p[1], p[2]));
    const int64_t centre[3] = {vm.sx / 2, vm.sy / 2, vm.sz / 2};
    for (const auto& q : vm.voxels) {
      if (q[3] == 0)
        return core::make_error(core::ErrorKind::format, {}, "XYZI", 0,
                                "a voxel of colour index 0 (reserved by the format)");
      // world = R_in·(v − centre) + t_in; the object's point p = Rᵀ·(world − T).
      int64_t w[3], d[3];
      for (int a = 0; a < 3; ++a) d[a] = int64_t(q[a]) - centre[a];
      for (int a = 0; a < 3; ++a)
        w[a] = in.rotation[a * 3] * d[0] + in.rotation[a * 3 + 1] * d[1] + in.rotation[a * 3 + 2] * d[2] +
               in.translation[a] - pl.translation[a];
      int64_t p[3];
      for (int a = 0; a < 3; ++a) p[a] = pl.rotation[a] * w[0] + pl.rotation[3 + a] * w[1] + pl.rotation[6 + a] * w[2];
      const int64_t c[3] = {p[0], -p[1], p[2]};
      for (int64_t x : c)
        if (x < -32768 || x > 32767)
          return core::make_error(core::ErrorKind::limit, {}, "nTRN", 0,
                                  "a voxel of \"" + in.name + "\" lands outside the int16 grid");
      const uint64_t k = key(int(c[0]), int(c[1]), int(c[2]));
      placed[o][k] = q[3] == 255 && c255.count(k) ? 255 : uint8_t(q[3] - 1);
    }
  }

  for (size_t o = 0; o < model.objects.size(); ++o) {
    core::Object& obj = model.objects[o];
    if (obj.lods.empty()) continue;
    if (placed[o].empty()) {  // its models were deleted: the object stays, without geometry
      obj.lods.clear();
      continue;
    }
    core::LodBlock& b0 = obj.lods[0];
    std::unordered_map<uint64_t, Original> orig;
    for (size_t i = 0; i < b0.voxels.size(); ++i)
      orig.emplace(key(b0.voxels.x[i], b0.voxels.y[i], b0.voxels.z[i]), Original{b0.voxels.normal[i], b0.voxels.colour[i]});
    const Placed& now = placed[o];
    bool same = now.size() == orig.size();
    for (auto it = now.begin(); same && it != now.end(); ++it) same = orig.count(it->first) != 0;
    const auto map = colour_map(orig, now);
    if (same) {
      for (size_t i = 0; i < b0.voxels.size(); ++i)
        b0.voxels.colour[i] = now.at(key(b0.voxels.x[i], b0.voxels.y[i], b0.voxels.z[i]));
    } else {
      auto edited = edit_block(b0, now, orig);
      if (!edited) { edited.error().chunk_path = "OBJECT_CONTAINER[" + std::to_string(o) + "]"; return edited.error(); }
      b0 = std::move(edited.value());
    }
    for (size_t l = 1; l < obj.lods.size(); ++l)
      for (auto& c : obj.lods[l].voxels.colour) c = map[c];
  }
  return model;
}

}  // namespace cvrsplat::import
