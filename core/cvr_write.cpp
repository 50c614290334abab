#include "core/cvr_write.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_map>

#include "core/chunks.h"

namespace cvrsplat::core {
namespace {

// ---- little-endian byte sink with nested chunk sizes (§1.1) ----
class Sink {
 public:
  std::vector<uint8_t> b;
  void u8(uint8_t v) { b.push_back(v); }
  void u16(uint16_t v) { u8(uint8_t(v)); u8(uint8_t(v >> 8)); }
  void i16(int16_t v) { u16(uint16_t(v)); }
  void u32(uint32_t v) { u16(uint16_t(v)); u16(uint16_t(v >> 16)); }
  void f32(float v) { uint32_t u; std::memcpy(&u, &v, 4); u32(u); }
  void vec(const Vec3s& v) { for (int16_t c : v) i16(c); }
  void str(const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }
  void zeros(size_t n) { b.insert(b.end(), n, 0); }
  void patch32(size_t at, uint32_t v) { for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i)); }
  // A chunk's size includes its 8-byte header.
  void begin(uint32_t tag) { open_.push_back(b.size()); u32(tag); u32(0); }
  void end() { size_t at = open_.back(); open_.pop_back(); patch32(at + 4, uint32_t(b.size() - at)); }
  void string_chunk(uint32_t tag, const std::string& s) { begin(tag); str(s); end(); }
  void u32_chunk(uint32_t tag, uint32_t v) { begin(tag); u32(v); end(); }

 private:
  std::vector<size_t> open_;
};

// The chunk every voxel-array error below is about.
constexpr const char* kVoxelObject = "VOXEL_OBJECT";

uint64_t key(int x, int y, int z) {
  return (uint64_t(uint16_t(x)) << 32) | (uint64_t(uint16_t(y)) << 16) | uint64_t(uint16_t(z));
}

// §2: direction code of a unit step (inverse of direction_steps()).
int dir_code(int dx, int dy, int dz) {
  const int dd = (dx + 1) * 9 + (dy + 1) * 3 + (dz + 1);
  return dd < 13 ? dd : dd - 1;
}
bool in_i16(int v) { return v >= -32768 && v <= 32767; }

// Positions → nodes at that position (repeats chained through next, lowest
// index first), and each position's occupied 26-neighbour positions in
// direction-code order, found once: the planner visits neighbours several
// times per voxel, and a walk over this list costs no look-up. Positions are
// found through a dense grid over the bounding box when that box is at most
// kGridPerNode cells per voxel (plus a constant), else through a hash map.
// A neighbour outside int16 is no neighbour (the key would wrap around).
struct PosIndex {
  static constexpr uint32_t kNone = ~0u;
  static constexpr uint64_t kGridPerNode = 32, kGridBase = 1 << 16;
  std::vector<uint32_t> first;                 // position → its lowest node
  std::vector<uint32_t> next;                  // node → next node at its position
  std::vector<uint32_t> pos_of;                // node → position
  std::vector<uint32_t> adj_begin;             // position → its range in adj_pos/adj_dir
  std::vector<uint32_t> adj_pos;
  std::vector<uint8_t> adj_dir;
  PosIndex(std::span<const int16_t> x, std::span<const int16_t> y, std::span<const int16_t> z)
      : next(x.size(), kNone), pos_of(x.size()) {
    const uint32_t n = uint32_t(x.size());
    if (n > 0) {
      const auto [x0, x1] = std::minmax_element(x.begin(), x.end());
      const auto [y0, y1] = std::minmax_element(y.begin(), y.end());
      const auto [z0, z1] = std::minmax_element(z.begin(), z.end());
      lo_ = {*x0, *y0, *z0};
      size_ = {*x1 - *x0 + 1, *y1 - *y0 + 1, *z1 - *z0 + 1};
      const uint64_t cells = uint64_t(size_[0]) * uint64_t(size_[1]) * uint64_t(size_[2]);
      if (cells <= kGridPerNode * n + kGridBase) grid_.assign(cells, kNone);
    }
    if (grid_.empty()) pos_.reserve(n * 2);
    std::vector<uint32_t> last;
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t& slot = grid_.empty() ? pos_.try_emplace(key(x[i], y[i], z[i]), kNone).first->second
                                     : grid_[cell(x[i], y[i], z[i])];
      if (slot == kNone) {
        slot = uint32_t(first.size());
        first.push_back(i);
        last.push_back(i);
      } else {
        next[last[slot]] = i;
        last[slot] = i;
      }
      pos_of[i] = slot;
    }
    const auto& steps = direction_steps();
    adj_begin.reserve(first.size() + 1);
    for (uint32_t p = 0; p < first.size(); ++p) {
      adj_begin.push_back(uint32_t(adj_pos.size()));
      const uint32_t i = first[p];
      for (int d = 0; d < 26; ++d) {
        const uint32_t q = find(x[i] + steps[d].dx, y[i] + steps[d].dy, z[i] + steps[d].dz);
        if (q == kNone) continue;
        adj_pos.push_back(q);
        adj_dir.push_back(uint8_t(d));
      }
    }
    adj_begin.push_back(uint32_t(adj_pos.size()));
  }
  uint32_t find(int px, int py, int pz) const {
    if (!grid_.empty()) {
      if (unsigned(px - lo_[0]) >= unsigned(size_[0]) || unsigned(py - lo_[1]) >= unsigned(size_[1]) ||
          unsigned(pz - lo_[2]) >= unsigned(size_[2]))
        return kNone;
      return grid_[cell(px, py, pz)];
    }
    if (!in_i16(px) || !in_i16(py) || !in_i16(pz)) return kNone;
    auto it = pos_.find(key(px, py, pz));
    return it == pos_.end() ? kNone : it->second;
  }
  template <class F> void at(int x, int y, int z, F&& f) const {
    const uint32_t p = find(x, y, z);
    if (p == kNone) return;
    for (uint32_t i = first[p]; i != kNone; i = next[i]) f(i);
  }
  // f(j, d) for every node j one step d from node i, in the order of d.
  template <class F> void neighbours(uint32_t i, F&& f) const {
    const uint32_t p = pos_of[i];
    for (uint32_t k = adj_begin[p]; k < adj_begin[p + 1]; ++k)
      for (uint32_t j = first[adj_pos[k]]; j != kNone; j = next[j]) f(j, int(adj_dir[k]));
  }

 private:
  size_t cell(int px, int py, int pz) const {
    return (size_t(px - lo_[0]) * size_t(size_[1]) + size_t(py - lo_[1])) * size_t(size_[2]) + size_t(pz - lo_[2]);
  }
  std::array<int, 3> lo_{}, size_{};
  std::vector<uint32_t> grid_;                  // cell → position, or empty
  std::unordered_map<uint64_t, uint32_t> pos_;  // key → position, without a grid
};

// Joins walks through voxels already in a walk, as the game's own exporter
// does (its files repeat 2549 positions): from a chain's end, a breadth-first
// search over occupied positions finds the nearest end of an unused walk
// within max_steps steps; the positions between are plotted again (same
// normal and colour, so the picture does not change). Longest walks first.
std::vector<std::vector<uint32_t>> bridge_walks(std::vector<std::vector<uint32_t>> walks, const PosIndex& index,
                                                std::span<const int16_t> x, std::span<const int16_t> y,
                                                std::span<const int16_t> z, int max_steps) {
  const uint32_t none = PosIndex::kNone;
  const uint32_t n = uint32_t(x.size());
  std::vector<uint32_t> end_of(n, none);  // 2·walk + (0 head, 1 tail)
  for (uint32_t w = 0; w < walks.size(); ++w) {
    end_of[walks[w].front()] = 2 * w;
    if (walks[w].size() > 1) end_of[walks[w].back()] = 2 * w + 1;
  }
  std::vector<uint8_t> used(walks.size(), 0);
  std::vector<uint32_t> seen(n, 0), parent(n, none), depth(n, 0);
  uint32_t stamp = 0;
  const auto& steps = direction_steps();
  // The representative node of a position: the first node stored there.
  auto rep = [&](int px, int py, int pz) {
    uint32_t r = none;
    index.at(px, py, pz, [&](uint32_t i) { if (r == none) r = i; });
    return r;
  };
  // Nearest usable walk end from node s; fills parent links between.
  auto search = [&](uint32_t s, uint32_t& found_node) {
    ++stamp;
    std::vector<uint32_t> queue{rep(x[s], y[s], z[s])};
    seen[queue[0]] = stamp;
    depth[queue[0]] = 0;
    parent[queue[0]] = none;
    for (size_t q = 0; q < queue.size(); ++q) {
      const uint32_t r = queue[q];
      if (int(depth[r]) >= max_steps) continue;
      for (int d = 0; d < 26; ++d) {
        const int px = x[r] + steps[d].dx, py = y[r] + steps[d].dy, pz = z[r] + steps[d].dz;
        const uint32_t t = rep(px, py, pz);
        if (t == none || seen[t] == stamp) continue;
        seen[t] = stamp;
        parent[t] = r;
        depth[t] = depth[r] + 1;
        uint32_t hit = none;
        index.at(px, py, pz, [&](uint32_t i) {
          if (hit == none && end_of[i] != none && !used[end_of[i] / 2]) hit = i;
        });
        if (hit != none) { found_node = hit; return t; }
        queue.push_back(t);
      }
    }
    return none;
  };
  std::vector<uint32_t> order(walks.size());
  for (uint32_t w = 0; w < walks.size(); ++w) order[w] = w;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return walks[a].size() > walks[b].size(); });
  std::vector<std::vector<uint32_t>> out;
  for (uint32_t w0 : order) {
    if (used[w0]) continue;
    used[w0] = 1;
    std::vector<uint32_t> chain = std::move(walks[w0]);
    for (int side = 0; side < 2; ++side) {
      for (uint32_t hit; ;) {
        const uint32_t last = search(chain.back(), hit);
        if (last == none) break;
        std::vector<uint32_t> between;  // positions strictly between the two ends
        for (uint32_t r = parent[last]; r != none && parent[r] != none; r = parent[r]) between.push_back(r);
        chain.insert(chain.end(), between.rbegin(), between.rend());
        const uint32_t w = end_of[hit] / 2;
        used[w] = 1;
        if (end_of[hit] % 2) std::reverse(walks[w].begin(), walks[w].end());
        chain.insert(chain.end(), walks[w].begin(), walks[w].end());
      }
      std::reverse(chain.begin(), chain.end());
    }
    out.push_back(std::move(chain));
  }
  return out;
}

}  // namespace

ChainPlan plan_chains(std::span<const int16_t> x, std::span<const int16_t> y,
                      std::span<const int16_t> z, int max_bridge) {
  const uint32_t n = uint32_t(x.size());
  const PosIndex index(x, y, z);
  const auto& steps = direction_steps();
  auto for_neighbours = [&](uint32_t i, auto&& f) { index.neighbours(i, f); };
  std::vector<uint8_t> visited(n, 0);
  // Unvisited 26-neighbours; the same for every node at a position, so kept per position.
  std::vector<uint32_t> pos_degree(index.first.size(), 0);
  for (uint32_t p = 0; p < index.first.size(); ++p)
    for_neighbours(index.first[p], [&](uint32_t, int) { ++pos_degree[p]; });
  auto degree = [&](uint32_t i) { return pos_degree[index.pos_of[i]]; };
  auto visit = [&](uint32_t i) {
    visited[i] = 1;
    const uint32_t p = index.pos_of[i];
    for (uint32_t k = index.adj_begin[p]; k < index.adj_begin[p + 1]; ++k) --pos_degree[index.adj_pos[k]];
  };
  // Warnsdorff: the unvisited neighbour with the fewest onward options, face
  // steps before edge and corner steps, then the lower index.
  auto best_next = [&](uint32_t i) {
    uint32_t best = PosIndex::kNone;
    uint64_t best_rank = ~uint64_t(0);
    for_neighbours(i, [&](uint32_t j, int d) {
      if (visited[j]) return;
      const Step s = steps[d];
      const uint64_t rank = (uint64_t(degree(j)) << 40) |
                            (uint64_t(std::abs(s.dx) + std::abs(s.dy) + std::abs(s.dz)) << 32) | j;
      if (rank < best_rank) { best_rank = rank; best = j; }
    });
    return best;
  };
  // Start walks at the least connected voxels first: they are the natural ends.
  // (A stable sort by degree, as one sort of (degree, index) keys.)
  std::vector<uint64_t> by_degree(n);
  for (uint32_t i = 0; i < n; ++i) by_degree[i] = uint64_t(degree(i)) << 32 | i;
  std::sort(by_degree.begin(), by_degree.end());
  std::vector<uint32_t> starts(n);
  for (uint32_t i = 0; i < n; ++i) starts[i] = uint32_t(by_degree[i]);
  // Each walk grows at its tail; when the tail is stuck, a Pósa rotation
  // (tail adjacent to w[i]: reverse w[i+1..]) makes w[i+1] the tail if it
  // still has unvisited neighbours. Then the same from the other end.
  std::vector<uint32_t> where(n, PosIndex::kNone);  // index in the current walk
  std::vector<std::vector<uint32_t>> walks;
  auto extend = [&](std::vector<uint32_t>& w) {
    for (int rotations = 0;;) {
      if (const uint32_t j = best_next(w.back()); j != PosIndex::kNone) {
        visit(j);
        where[j] = uint32_t(w.size());
        w.push_back(j);
        continue;
      }
      if (++rotations > 256) return;
      uint32_t pivot = PosIndex::kNone;
      for_neighbours(w.back(), [&](uint32_t u, int) {
        const uint32_t i = where[u];
        if (pivot == PosIndex::kNone && i != PosIndex::kNone && i + 2 < w.size() && degree(w[i + 1]) > 0)
          pivot = i;
      });
      if (pivot == PosIndex::kNone) return;
      std::reverse(w.begin() + pivot + 1, w.end());
      for (size_t k = pivot + 1; k < w.size(); ++k) where[w[k]] = uint32_t(k);
    }
  };
  for (uint32_t s : starts) {
    if (visited[s]) continue;
    std::vector<uint32_t> w{s};
    visit(s);
    where[s] = 0;
    extend(w);
    std::reverse(w.begin(), w.end());
    for (size_t k = 0; k < w.size(); ++k) where[w[k]] = uint32_t(k);
    extend(w);
    for (uint32_t v : w) where[v] = PosIndex::kNone;
    walks.push_back(std::move(w));
  }
  // Splice short walks into others: walk A = h..t fits between u and its
  // successor v when h ~ u and t ~ v (either orientation), or joins an end.
  // Doubly linked nodes keep each splice O(|A|).
  const uint32_t none = PosIndex::kNone;
  std::vector<uint32_t> nxt(n, none), prv(n, none), wid(n), head, tail, size;
  for (uint32_t w = 0; w < walks.size(); ++w) {
    const auto& walk = walks[w];
    for (size_t k = 0; k < walk.size(); ++k) {
      wid[walk[k]] = w;
      if (k > 0) prv[walk[k]] = walk[k - 1];
      if (k + 1 < walk.size()) nxt[walk[k]] = walk[k + 1];
    }
    head.push_back(walk.front());
    tail.push_back(walk.back());
    size.push_back(uint32_t(walk.size()));
  }
  auto adjacent = [&](uint32_t a, uint32_t b) {
    const int d = std::max({std::abs(x[a] - x[b]), std::abs(y[a] - y[b]), std::abs(z[a] - z[b])});
    return d == 1;
  };
  auto flip = [&](uint32_t w) {  // reverse walk w in place
    for (uint32_t k = head[w]; k != none; k = prv[k]) std::swap(nxt[k], prv[k]);
    std::swap(head[w], tail[w]);
  };
  // Links walk a (h..t) after node u of walk b, before u's successor (or at b's tail).
  auto splice_after = [&](uint32_t a, uint32_t u) {
    const uint32_t b = wid[u], v = nxt[u];
    for (uint32_t k = head[a]; k != none; k = nxt[k]) wid[k] = b;
    nxt[u] = head[a]; prv[head[a]] = u;
    nxt[tail[a]] = v;
    if (v != none) prv[v] = tail[a]; else tail[b] = tail[a];
    size[b] += size[a];
    size[a] = 0;
  };
  std::vector<uint32_t> by_size(walks.size());
  for (uint32_t w = 0; w < walks.size(); ++w) by_size[w] = w;
  std::stable_sort(by_size.begin(), by_size.end(), [&](uint32_t a, uint32_t b) { return size[a] < size[b]; });
  for (int pass = 0; pass < 2; ++pass)
    for (uint32_t a : by_size) {
      if (size[a] == 0) continue;  // already spliced into another walk
      for (int orient = 0; orient < 2; ++orient, flip(a)) {
        uint32_t target = none;
        for_neighbours(head[a], [&](uint32_t u, int) {
          if (target != none || wid[u] == a) return;
          // u's successor next to a's tail (insert), or u ends its walk (join).
          if (nxt[u] == none || prv[u] == none || adjacent(tail[a], nxt[u])) target = u;
        });
        if (target == none) continue;
        if (nxt[target] != none && !adjacent(tail[a], nxt[target])) flip(wid[target]);  // u was a head
        splice_after(a, target);
        break;
      }
    }
  walks.clear();
  for (uint32_t w = 0; w < size.size(); ++w) {
    if (size[w] == 0) continue;
    std::vector<uint32_t> walk;
    for (uint32_t k = head[w]; k != none; k = nxt[k]) walk.push_back(k);
    walks.push_back(std::move(walk));
  }
  if (max_bridge > 0 && walks.size() > 1) walks = bridge_walks(std::move(walks), index, x, y, z, max_bridge);
  // Longest last (engine-details §7: the game stops drawing groups once the
  // entries already drawn reach the header count).
  std::stable_sort(walks.begin(), walks.end(),
                   [](const auto& a, const auto& b) { return a.size() < b.size(); });
  ChainPlan plan;
  for (const auto& w : walks) {
    plan.order.insert(plan.order.end(), w.begin(), w.end());
    plan.walk_sizes.push_back(uint32_t(w.size()));
  }
  return plan;
}

Result<LodBlock> chain_block(const LodBlock& in, bool stop_entries, int bridge_steps, BlockStats* stats) {
  const Voxels& v = in.voxels;
  const size_t n = v.size();
  if (v.y.size() != n || v.z.size() != n || v.normal.size() != n || v.colour.size() != n)
    return make_error(ErrorKind::format, {}, kVoxelObject, 0, "voxel arrays of different lengths");
  for (size_t i = 0; i < n; ++i)
    if (v.normal[i] > 2047)
      return make_error(ErrorKind::format, {}, kVoxelObject, 0, "normal code above 2047");
  const ChainPlan plan = plan_chains(v.x, v.y, v.z, bridge_steps);

  LodBlock out;
  out.units_per_voxel = in.units_per_voxel;
  out.voxels.reserve(n);
  const auto& steps = direction_steps();
  const uint32_t stop = stop_entries ? 1 : 0;
  size_t at = 0;
  for (uint32_t len : plan.walk_sizes) {
    Chain c;
    c.first = uint32_t(out.voxels.size());
    c.count = len;
    c.entries = len + stop;
    int lo[3] = {32767, 32767, 32767}, hi[3] = {-32768, -32768, -32768};
    for (uint32_t k = 0; k < len; ++k) {
      const uint32_t i = plan.order[at + k];
      const int p[3] = {v.x[i], v.y[i], v.z[i]};
      int d;
      if (k > 0) {
        const uint32_t prev = plan.order[at + k - 1];
        d = dir_code(p[0] - v.x[prev], p[1] - v.y[prev], p[2] - v.z[prev]);
      } else if (len > 1) {  // the start sits one step back along the first step
        const uint32_t nx = plan.order[at + 1];
        d = dir_code(v.x[nx] - p[0], v.y[nx] - p[1], v.z[nx] - p[2]);
      } else {
        d = dir_code(-1, 0, 0);
      }
      if (k == 0) {
        const int s[3] = {p[0] - steps[d].dx, p[1] - steps[d].dy, p[2] - steps[d].dz};
        for (int a = 0; a < 3; ++a)
          if (!in_i16(s[a]))
            return make_error(ErrorKind::format, {}, kVoxelObject, 0, "chain start outside int16");
        c.start = Vec3s{int16_t(s[0]), int16_t(s[1]), int16_t(s[2])};
      }
      for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], p[a]); hi[a] = std::max(hi[a], p[a]); }
      out.voxels.x.push_back(v.x[i]);
      out.voxels.y.push_back(v.y[i]);
      out.voxels.z.push_back(v.z[i]);
      out.voxels.normal.push_back(v.normal[i]);
      out.voxels.colour.push_back(v.colour[i]);
      out.voxels.dir.push_back(uint8_t(d));
    }
    // The group origin G is the group's minimum corner, so its bbox starts at 0.
    for (int a = 0; a < 3; ++a) {
      if (hi[a] - lo[a] + 1 > 32767)
        return make_error(ErrorKind::format, {}, kVoxelObject, 0, "group extent above int16");
      c.origin[a] = int16_t(lo[a]);
      c.bbox_extent[a] = int16_t(hi[a] - lo[a] + 1);
    }
    out.chains.push_back(c);
    at += len;
  }

  int lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};
  if (n > 0)
    for (int a = 0; a < 3; ++a) {
      const auto& axis = a == 0 ? v.x : a == 1 ? v.y : v.z;
      auto [mn, mx] = std::minmax_element(axis.begin(), axis.end());
      lo[a] = *mn;
      hi[a] = *mx;
      if (hi[a] - lo[a] + 1 > 32767)
        return make_error(ErrorKind::format, {}, kVoxelObject, 0, "block extent above int16");
    }
  for (int a = 0; a < 3; ++a) {
    out.bbox_min[a] = int16_t(lo[a]);
    out.bbox_extent[a] = int16_t(hi[a] - lo[a] + 1);
  }
  const size_t written = out.voxels.size();  // n plus the bridges' repeats
  const uint32_t stop_flag = stop_entries ? kFlagStop : 0;
  if (out.chains.size() <= 1) {
    // One walk: the plain chain of §1.3, its start in the header's +0x20.
    out.flags = stop_flag;
    Chain c = out.chains.empty() ? Chain{} : out.chains[0];
    c.origin = Vec3s{};
    c.bbox_min = out.bbox_min;
    c.bbox_extent = out.bbox_extent;
    c.entries = uint32_t(written) + stop;
    c.first = 0;
    c.count = uint32_t(written);
    out.start = c.start;
    out.chains.assign(1, c);
    out.declared_count = c.entries;  // flag 8 without jumps: entries incl. STOP
  } else {
    out.flags = kFlagJumpGroups | stop_flag;
    out.start = out.chains[0].start;  // real files: +0x20 = first group's start
    out.declared_count = uint32_t(written);  // real voxels (§1.3)
    // engine-details §7: every group is drawn only if the entries before the
    // last group stay below +0x26; when the walks are too short for that,
    // declare all entries instead (the game then draws them all).
    const uint64_t before_last = uint64_t(written) + stop * out.chains.size() - out.chains.back().entries;
    if (before_last >= out.declared_count) {
      out.declared_count = uint32_t(written + stop * out.chains.size());
      if (stats) stats->count_raised = true;
    }
  }
  if (stats) {
    stats->voxels = written;
    stats->repeats = written - n;
    stats->groups = out.jump_groups() ? out.chains.size() : 0;
    stats->declared = out.declared_count;
  }
  return out;
}

namespace {

// Checks that a block's chains walk onto its voxels (move, then plot; §2).
Status check_walk(const LodBlock& b) {
  const auto& steps = direction_steps();
  const bool stop = (b.flags & kFlagStop) != 0;
  size_t expect_first = 0;
  for (const Chain& c : b.chains) {
    if (c.first != expect_first || uint64_t(c.first) + c.count > b.voxels.size())
      return make_error(ErrorKind::format, {}, kVoxelObject, 0, "chains do not cover the voxels in order");
    if (c.entries != c.count + (stop ? 1u : 0u))
      return make_error(ErrorKind::format, {}, kVoxelObject, 0,
                        "chain entry count does not match its voxels");
    int p[3] = {c.start[0], c.start[1], c.start[2]};
    for (uint32_t k = c.first; k < c.first + c.count; ++k) {
      if (b.voxels.dir[k] >= 26)
        return make_error(ErrorKind::format, {}, kVoxelObject, 0, "direction code above 25");
      const Step s = steps[b.voxels.dir[k]];
      p[0] += s.dx; p[1] += s.dy; p[2] += s.dz;
      if (p[0] != b.voxels.x[k] || p[1] != b.voxels.y[k] || p[2] != b.voxels.z[k])
        return make_error(ErrorKind::format, {}, kVoxelObject, 0,
                          "direction codes do not walk onto the voxels");
      if (b.voxels.normal[k] > 2047)
        return make_error(ErrorKind::format, {}, kVoxelObject, 0, "normal code above 2047");
    }
    expect_first += c.count;
  }
  if (expect_first != b.voxels.size())
    return make_error(ErrorKind::format, {}, kVoxelObject, 0, "voxels outside every chain");
  if (!b.jump_groups() && b.chains.size() != 1)
    return make_error(ErrorKind::format, {}, kVoxelObject, 0, "a block without jump groups holds one chain");
  return Ok{};
}

uint32_t block_bytes(const LodBlock& b) {
  uint32_t bytes = kVoxelHeaderSize + kBlockPadding;
  for (const Chain& c : b.chains) bytes += (b.jump_groups() ? kJumpHeaderSize : 0) + 3 * c.entries;
  return bytes;
}

void put_entries(Sink& s, const LodBlock& b, const Chain& c) {
  const Voxels& v = b.voxels;
  // §1.3 entry: dir<<3 | normal_hi3, normal_lo8, colour.
  for (uint32_t k = c.first; k < c.first + c.count; ++k) {
    s.u8(uint8_t(v.dir[k] << 3 | (v.normal[k] >> 8)));
    s.u8(uint8_t(v.normal[k]));
    s.u8(v.colour[k]);
  }
  if (c.entries > c.count) {  // §2: the STOP repeats the previous entry's normal and colour
    const bool any = c.count > 0;
    const uint32_t last = c.first + c.count - 1;
    s.u8(uint8_t(kDirStop << 3 | (any ? v.normal[last] >> 8 : 0)));
    s.u8(any ? uint8_t(v.normal[last]) : 0);
    s.u8(any ? v.colour[last] : 0);
  }
}

// One VOXEL_OBJECT payload: the LOD blocks, each with its header, chains and
// 5 bytes of padding; offsets relative to each block's header (§1.3).
void put_voxel_object(Sink& s, const std::vector<LodBlock>& lods) {
  std::vector<uint32_t> len(lods.size());
  uint32_t total = 0;
  for (size_t i = 0; i < lods.size(); ++i) total += len[i] = block_bytes(lods[i]);
  uint32_t remaining = total;
  for (size_t i = 0; i < lods.size(); ++i) {
    const LodBlock& b = lods[i];
    const bool more = i + 1 < lods.size();
    s.u32((b.flags & ~kFlagNextLod) | (more ? kFlagNextLod : 0));
    s.u32(remaining);                   // +0x04: bytes to the payload end
    s.f32(b.units_per_voxel);           // +0x08
    s.u32(more ? len[i] : remaining);   // +0x0C: next header, else = +0x04
    s.u32(len[i] - 1);                  // +0x10: last byte of this block
    s.vec(b.bbox_extent);               // +0x14
    s.vec(b.bbox_min);                  // +0x1A
    s.vec(b.start);                     // +0x20
    s.u32(b.declared_count);            // +0x26
    for (const Chain& c : b.chains) {
      if (b.jump_groups()) {
        s.vec(c.origin);
        s.vec(c.bbox_min);
        s.vec(c.bbox_extent);
        s.vec(Vec3s{int16_t(c.start[0] - c.origin[0]), int16_t(c.start[1] - c.origin[1]),
                    int16_t(c.start[2] - c.origin[2])});
        s.u32(c.entries);
        s.u32(0);  // JumpFlags
      }
      put_entries(s, b, c);
    }
    s.zeros(kBlockPadding);
    remaining -= len[i];
  }
}

}  // namespace

Result<std::vector<uint8_t>> write_cvr(const Model& model, const WriteOptions& options,
                                       WriteStats* stats) {
  const bool stops = model.version > 10.05f;  // v10.0 files carry no STOP entries
  // Chains first: everything that can fail happens before any byte is laid out.
  std::vector<std::vector<LodBlock>> blocks(model.objects.size());
  if (stats) *stats = WriteStats{};
  for (size_t o = 0; o < model.objects.size(); ++o) {
    const Object& obj = model.objects[o];
    const std::string where = "OBJECT_CONTAINER[" + std::to_string(o) + "]";
    for (size_t l = 0; l < obj.lods.size(); ++l) {
      BlockStats bs;
      bs.object = o;
      bs.lod = l;
      if (options.keep_chains) {
        Status ok = check_walk(obj.lods[l]);
        if (!ok) {
          ok.error().chunk_path = where;
          return ok.error();
        }
        blocks[o].push_back(obj.lods[l]);
        bs.voxels = obj.lods[l].voxels.size();
        bs.groups = obj.lods[l].jump_groups() ? obj.lods[l].chains.size() : 0;
        bs.declared = obj.lods[l].declared_count;
      } else {
        auto b = chain_block(obj.lods[l], stops, options.bridge_steps, &bs);
        if (!b) {
          b.error().chunk_path = where;
          return b.error();
        }
        blocks[o].push_back(std::move(b.value()));
      }
      if (stats) stats->blocks.push_back(bs);
    }
    if (obj.has_animation) {
      const Animation& a = obj.anim;
      if (a.flags.size() < model.frames || a.location.size() < model.frames ||
          a.matrix.size() < model.frames)
        return make_error(ErrorKind::format, {}, where, 0, "animation track shorter than the frame count");
    }
  }

  Sink s;
  s.begin(kTagFile);
  s.begin(kTagVersion); s.f32(model.version); s.end();
  s.string_chunk(kTagDbName, model.db_name);
  s.begin(kTagPaletteContainer);
  s.string_chunk(kTagPaletteName, model.palette_name);
  s.begin(kTagPaletteData);  // §1.1: first, last, rgb[256][3], shade[24][256]
  s.u8(model.first_index);
  s.u8(model.last_index);
  for (const auto& rgb : model.palette) for (uint8_t c : rgb) s.u8(c);
  s.b.insert(s.b.end(), model.shade.begin(), model.shade.end());
  s.end();
  if (model.material) {
    s.begin(kTagMaterial);  // §1.1: u16 count, u16 unknown, u16[24][256]
    s.u16(model.material->count);
    s.u16(model.material->unknown);
    for (uint16_t v : model.material->table) s.u16(v);
    s.end();
  }
  s.end();
  s.begin(kTagSceneContainer);
  s.string_chunk(kTagSceneName, model.scene_name);
  s.u32_chunk(kTagObjectCounter, uint32_t(model.objects.size()));
  s.u32_chunk(kTagFrameCounter, model.frames);
  for (size_t o = 0; o < model.objects.size(); ++o) {
    const Object& obj = model.objects[o];
    s.begin(kTagObjectContainer);
    s.string_chunk(kTagObjectName, obj.name);
    if (!blocks[o].empty()) {
      s.begin(kTagGeometryContainer);
      s.begin(kTagVoxelObject);
      put_voxel_object(s, blocks[o]);
      s.end();
      s.end();
    }
    if (obj.has_animation) {  // §1.1: strides 1, 12 and 36 bytes per frame
      s.begin(kTagAnimationContainer);
      s.begin(kTagObjectFlag);
      for (uint32_t f = 0; f < model.frames; ++f) s.u8(obj.anim.flags[f]);
      s.end();
      s.begin(kTagObjectLocation);
      for (uint32_t f = 0; f < model.frames; ++f) for (float c : obj.anim.location[f]) s.f32(c);
      s.end();
      s.begin(kTagObjectMatrix);
      for (uint32_t f = 0; f < model.frames; ++f) for (float c : obj.anim.matrix[f]) s.f32(c);
      s.end();
      s.end();
    }
    s.end();
  }
  s.end();
  s.end();
  if (stats) stats->bytes = s.b.size();
  return std::move(s.b);
}

LodBlock downsample_block(const LodBlock& block, float factor) {
  LodBlock out;
  out.units_per_voxel = block.units_per_voxel * factor;
  const Voxels& v = block.voxels;
  struct Pick { uint32_t index; float dist2; };
  std::unordered_map<uint64_t, Pick> cells;
  cells.reserve(v.size());
  for (uint32_t i = 0; i < v.size(); ++i) {
    const float p[3] = {v.x[i] / factor, v.y[i] / factor, v.z[i] / factor};
    float d2 = 0;
    int c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = int(std::lround(p[a]));
      d2 += (p[a] - float(c[a])) * (p[a] - float(c[a]));
    }
    auto [it, fresh] = cells.try_emplace(key(c[0], c[1], c[2]), Pick{i, d2});
    if (!fresh && d2 < it->second.dist2) it->second = Pick{i, d2};
  }
  std::vector<std::pair<uint64_t, Pick>> sorted(cells.begin(), cells.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  out.voxels.reserve(sorted.size());
  for (const auto& [k, pick] : sorted) {
    out.voxels.x.push_back(int16_t(uint16_t(k >> 32)));
    out.voxels.y.push_back(int16_t(uint16_t(k >> 16)));
    out.voxels.z.push_back(int16_t(uint16_t(k)));
    out.voxels.normal.push_back(v.normal[pick.index]);
    out.voxels.colour.push_back(v.colour[pick.index]);
  }
  return out;
}

void add_lod_chain(Model& model, int levels) {
  if (levels <= 1) return;
  for (Object& obj : model.objects) {
    if (obj.lods.empty()) continue;
    obj.lods.resize(1);
    for (int l = 1; l < levels; ++l) obj.lods.push_back(downsample_block(obj.lods.back(), 1.3f));
  }
}

}  // namespace cvrsplat::core
