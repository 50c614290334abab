// Compiled with -ffp-contract=off (render/CMakeLists.txt): the per-view
// float setup must round exactly as the game's float32 stores do.
#include "render/prepare.h"

#include <algorithm>
#include <cmath>

#include "render/camera.h"
#include "render/extent_bound.h"
#include "render/prepare_cache.h"
#include "render/detail/fixed_steps.h"

namespace cvrsplat::render {
namespace {

constexpr size_t kPad = kColourTablePad;
constexpr size_t kLevelTable = 2048 + kPad;
constexpr size_t kColourTable = size_t(core::kLevels) * core::kColours + kPad;

// F mod N in [0, N), N the file's FRAME_COUNTER at its full 32-bit width
// (a count above INT_MAX is no longer read as negative).
int64_t wrap(int64_t f, uint32_t n) {
  if (n == 0) return 0;
  const int64_t r = f % int64_t(n);
  return r < 0 ? r + int64_t(n) : r;
}

}  // namespace

// engine-render §4 (0x644aa0): the coarsest LOD whose voxel is <= √2 px.
int choose_lod(const core::Object& obj, float s, int forced) {
  const int n = int(obj.lods.size());
  if (forced >= 0) return std::min(forced, n - 1);
  const double limit = double(1.4142f);
  int cur = 0;
  while ((obj.lods[cur].flags & core::kFlagNextLod) && cur + 1 < n &&
         double(s) * obj.lods[cur].units_per_voxel < limit) {
    if (!(double(s) * obj.lods[cur + 1].units_per_voxel <= limit)) break;
    ++cur;
  }
  return cur;
}

namespace {

uint16_t rgb555(const std::array<uint8_t, 3>& c) {
  return uint16_t(((c[0] >> 3) << 10) | ((c[1] >> 3) << 5) | (c[2] >> 3));
}

// --light-model lambert: level = round(23·max(0, n·ℓ)) with the decoded
// normal taken to the world frame and turned toward the viewer (cvr-format §3.1).
void lambert_levels(const Camera& cam, const core::Mat3f& M, const core::Vec3f& light,
                    bool travels, uint8_t* out) {
  double RM[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      RM[3 * i + j] = double(cam.R[3 * i]) * M[j] + double(cam.R[3 * i + 1]) * M[3 + j] +
                      double(cam.R[3 * i + 2]) * M[6 + j];
  double l[3] = {light[0], light[1], light[2]};
  const double ll = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
  for (double& v : l) v = ll > 0 ? (travels ? -v : v) / ll : 0;
  const double to_cam[3] = {0, -double(cam.C[7]), -double(cam.C[8])};
  const auto& normals = core::normal_table();
  for (int n = 0; n < 2048; ++n) {
    const auto& q = normals[n];
    double w[3];
    for (int i = 0; i < 3; ++i) w[i] = RM[3 * i] * q[0] + RM[3 * i + 1] * q[1] + RM[3 * i + 2] * q[2];
    const double len = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double d = len > 0 ? (w[0] * l[0] + w[1] * l[1] + w[2] * l[2]) / len : 0;
    if (w[0] * to_cam[0] + w[1] * to_cam[1] + w[2] * to_cam[2] < 0) d = -d;
    out[n] = uint8_t(std::lround(23 * std::max(0.0, std::min(1.0, d))));
  }
}

}  // namespace

const PaletteRgb& Scene::rgb() const {
  static const PaletteRgb black{};
  if (palette) return *palette;
  for (const auto& p : parts)
    if (p.model) return p.model->palette;
  return black;
}

Canvas game_cell(int zoom) {
  const int z = zoom + 16;
  return Canvas{100 * z / 16, 75 * z / 16, 50 * z / 16, 50 * z / 16};
}

float view_scale(const ViewSpec& spec) {
  // cvr-format §4.5: (zoom+16)·0.07·0.0625, stored as float32.
  float s = spec.scale ? *spec.scale : float(double(spec.zoom + 16) * double(0.07f) * 0.0625);
  if (spec.scale_num != spec.scale_den && spec.scale_den != 0)
    s = float(double(s) * spec.scale_num / spec.scale_den);
  return s;
}

void retarget_view(PreparedView& view, const Canvas& canvas) {
  view.canvas = canvas;
  view.origin_x = canvas.ax - 128;
  view.origin_y = canvas.ay - 128;
}

// The animation slot of object I for this part (cvr-format §1.4: an
// animation-only file drives a geometry file by object index).
const core::Animation* part_animation(const ScenePart& part, size_t i) {
  if (part.anim && i < part.anim->objects.size() && part.anim->objects[i].has_animation)
    return &part.anim->objects[i].anim;
  const auto& obj = part.model->objects[i];
  return obj.has_animation ? &obj.anim : nullptr;
}

std::vector<uint32_t> first_slots(const Scene& scene) {
  std::vector<uint32_t> first;
  uint32_t n = 0;
  for (const ScenePart& part : scene.parts) {
    first.push_back(n);
    if (part.model) n += uint32_t(part.model->objects.size());
  }
  first.push_back(n);  // the number of slots
  return first;
}

std::optional<ObjectPose> object_pose(const ScenePart& part, size_t oi, const ViewSpec& spec) {
  if (!part.model || part.model->objects[oi].lods.empty()) return std::nullopt;
  const core::Model& anim_model = part.anim ? *part.anim : *part.model;
  const int64_t frame = wrap(part.frame >= 0 ? part.frame : spec.frame, anim_model.frames);
  const core::Animation* anim = part_animation(part, oi);
  ObjectPose pose{{1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}};
  core::Vec3f& L = pose.location;
  if (anim) {
    if (size_t(frame) < anim->flags.size() && (anim->flags[frame] & 0x80)) return std::nullopt;
    if (size_t(frame) < anim->location.size()) L = anim->location[frame];
    if (size_t(frame) < anim->matrix.size()) pose.matrix = anim->matrix[frame];
  }
  // cvr-format §1.4: add_object adds the attachment offset to L (float32).
  for (int a = 0; a < 3; ++a) L[a] = float(double(L[a]) + part.offset[a]);
  if (spec.offset[0] != 0 || spec.offset[1] != 0 || spec.offset[2] != 0)
    for (int a = 0; a < 3; ++a) L[a] = float(double(L[a]) + spec.offset[a]);
  return pose;
}

namespace {

// The fields of PO that follow from the object, its pose and the spec
// (PrepareCache's key), its chain starts appended to CHAINS; false when the
// projection is not finite. A NaN or infinite pose (or units per voxel) has
// no place on screen: the object is left out of the frame
// (render/scene_warnings.h says so) rather than cast to garbage positions
// or a huge --fit canvas.
bool prepare_object(const Camera& cam, const core::Object& obj, const ObjectPose& pose, const ViewSpec& spec,
                    float scale, PreparedObject& po, std::vector<ChainStart>& chains) {
  const core::Mat3f& M = pose.matrix;
  const core::Vec3f& L = pose.location;
  po.lod_index = choose_lod(obj, scale, spec.lod);
  po.lod = &obj.lods[po.lod_index];
  const float upp = po.lod->units_per_voxel;
  po.small = double(upp) * double(scale) <= 0.5;  // engine-render §3
  const Projection pr = project_object(cam, M, L, upp);
  if (!std::all_of(pr.P, pr.P + 9, [](float v) { return std::isfinite(v); }) ||
      !std::all_of(pr.t, pr.t + 3, [](float v) { return std::isfinite(v); }))
    return false;
  std::copy(pr.P, pr.P + 9, po.P);
  std::copy(pr.t, pr.t + 3, po.t);
  // engine-details §2: the rounded matrix; the steps are its exact integer sums (walk.h).
  detail::fixed_matrix(pr.P, po.mr);
  po.cover_half_x = 0.5f * (std::fabs(pr.P[0]) + std::fabs(pr.P[1]) + std::fabs(pr.P[2]));
  po.cover_half_y = 0.5f * (std::fabs(pr.P[3]) + std::fabs(pr.P[4]) + std::fabs(pr.P[5]));
  if (spec.light_model == LightModel::engine) {
    po.light = object_light(cam, pr, upp, spec.light);
    po.level_of_normal = light_row(po.light);
  }
  po.matrix = M;
  po.location = L;
  // engine-details §7: jump groups are drawn while the running entry sum
  // is below the header's count; a plain chain is always drawn.
  const size_t drawn = po.lod->chains_drawn_by_engine();
  for (size_t ci = 0; ci < drawn; ++ci) {
    const core::Chain& ch = po.lod->chains[ci];
    ChainStart cs;
    std::copy(ch.start.begin(), ch.start.end(), cs.pos);
    const FixedStart fs = chain_start(pr, cs.pos);
    cs.x = fs.x;
    cs.y = fs.y;
    cs.z = fs.z;
    cs.first = ch.first;
    cs.count = ch.count;
    chains.push_back(cs);
  }
  return true;
}

// Every object of PART prepared at SPEC, from CACHE or computed into
// SCRATCH and added (prepare_cache.h); SCRATCH itself when the cache is full.
// With BOXES a new entry gets its objects' bounds, taken on VIEW (whose
// canvas and splat mode are set and whose chains are empty: the entry's are
// lent to it for that).
const PrepareCache::Entry* cached_part(PrepareCache& cache, const ScenePart& part, const ViewSpec& spec,
                                       const Camera& cam, float scale, const LodBoxes* boxes,
                                       PreparedView& view, PrepareCache::Entry& scratch) {
  const PrepareCache::Key key = PrepareCache::key(part, spec, scale);
  if (const PrepareCache::Entry* e = cache.find(key)) return e;
  scratch.objects.assign(part.model->objects.size(), PreparedObject{});
  scratch.chains.clear();
  scratch.bounds.clear();
  for (size_t oi = 0; oi < scratch.objects.size(); ++oi) {
    const std::optional<ObjectPose> pose = object_pose(part, oi, spec);
    PreparedObject& po = scratch.objects[oi];
    po.first_chain = uint32_t(scratch.chains.size());
    if (!pose || !prepare_object(cam, part.model->objects[oi], *pose, spec, scale, po, scratch.chains)) {
      po = PreparedObject{};  // lod == nullptr: not drawn
      continue;
    }
    po.chain_count = uint32_t(scratch.chains.size()) - po.first_chain;
  }
  if (boxes) {
    std::swap(view.chains, scratch.chains);
    for (const PreparedObject& po : scratch.objects)
      scratch.bounds.push_back(po.lod ? object_extent_bound(view, po, *boxes) : std::optional<PixelBox>{});
    std::swap(view.chains, scratch.chains);
  }
  const PrepareCache::Entry* kept = cache.insert(key, scratch);
  return kept ? kept : &scratch;
}

}  // namespace

void prepare_view(const Scene& scene, const ViewSpec& spec, const Canvas& canvas,
                  PreparedView& out, const PrepareHints& hints) {
  retarget_view(out, canvas);
  out.scale = view_scale(spec);
  out.splat = spec.splat;
  out.want_rgb555 = spec.colour == ColourPath::material;
  out.objects.clear();
  out.chains.clear();
  std::vector<std::optional<PixelBox>>* bounds = hints.boxes ? hints.bounds : nullptr;
  if (bounds) bounds->clear();

  const Camera cam = make_camera(spec.facing, out.scale);
  // spec.light is used as stored, like the game's float32 copy of 0x68b9c0:
  // normalising again would move the last bit (the engine rule takes acos of the raw z).
  const bool per_object_levels = spec.light_model != LightModel::engine;
  const PaletteRgb& scene_rgb = scene.rgb();

  // Per-part colour tables with padding so the SIMD gathers stay inside:
  // the cache's copies on the palette path, else copied into the view.
  // Parts none of whose objects are asked for (hints.only) are skipped
  // whole: a sheet's views of the moving objects need no table or cache
  // lookup for the parts that stay still.
  const size_t parts = scene.parts.size();
  thread_local std::vector<uint8_t> asked;
  asked.assign(parts, 0);
  for (size_t pi = 0, slot = 0; pi < parts; ++pi) {
    const ScenePart& part = scene.parts[pi];
    if (!part.model) continue;
    const size_t n = part.model->objects.size();
    asked[pi] = !hints.only || std::any_of(hints.only->begin() + ptrdiff_t(slot),
                                           hints.only->begin() + ptrdiff_t(slot + n), [](uint8_t f) { return f; });
    slot += n;
  }
  thread_local std::vector<const uint8_t*> tables;
  tables.assign(parts, nullptr);
  bool own_tables = false;
  for (size_t pi = 0; pi < parts; ++pi) {
    const ScenePart& part = scene.parts[pi];
    if (!asked[pi]) continue;
    if (hints.cache && !out.want_rgb555)
      tables[pi] = hints.cache->colour_table(part.colour_table ? part.colour_table->data() : part.model->shade.data());
    own_tables |= !tables[pi];
  }
  out.colour_tables.resize(own_tables ? parts * kColourTable : 0);
  out.rgb555_tables.resize(out.want_rgb555 ? parts * kColourTable : 0);
  for (size_t pi = 0; pi < parts && own_tables; ++pi) {
    const ScenePart& part = scene.parts[pi];
    if (!asked[pi] || tables[pi]) continue;
    const uint8_t* src = part.colour_table ? part.colour_table->data() : part.model->shade.data();
    uint8_t* dst = out.colour_tables.data() + pi * kColourTable;
    tables[pi] = dst;
    std::copy(src, src + core::kLevels * core::kColours, dst);
    std::fill(dst + core::kLevels * core::kColours, dst + kColourTable, 0);
    if (!out.want_rgb555) continue;
    // Material path: MATERIAL[level][colour] where present, else palette[table].
    uint16_t* m = out.rgb555_tables.data() + pi * kColourTable;
    const PaletteRgb& rgb = part.colour_table ? scene_rgb : part.model->palette;
    for (int k = 0; k < core::kLevels * core::kColours; ++k)
      m[k] = (!part.colour_table && part.model->material) ? part.model->material->table[k]
                                                          : rgb555(rgb[dst[k]]);
    std::fill(m + core::kLevels * core::kColours, m + kColourTable, 0);
  }

  // With a cache, every part's entry first: the view's storage is then
  // reserved once (a fresh view grew by doubling, copying every object).
  thread_local std::vector<const PrepareCache::Entry*> cached;
  thread_local std::vector<PrepareCache::Entry> scratch;  // per part, for a full cache
  cached.assign(parts, nullptr);
  if (hints.cache && scratch.size() < parts) scratch.resize(parts);
  size_t objects = 0, chains = 0;
  for (size_t pi = 0; pi < parts; ++pi) {
    const ScenePart& part = scene.parts[pi];
    if (!asked[pi]) continue;
    objects += part.model->objects.size();
    if (!hints.cache) continue;
    cached[pi] = cached_part(*hints.cache, part, spec, cam, out.scale, bounds ? hints.boxes : nullptr, out,
                             scratch[pi]);
    chains += cached[pi]->chains.size();
  }
  out.objects.reserve(objects);
  out.chains.reserve(chains);

  size_t level_tables = 0;
  uint32_t slot = 0;
  for (size_t pi = 0; pi < parts; ++pi) {
    const ScenePart& part = scene.parts[pi];
    if (!part.model) continue;
    if (!asked[pi]) {
      slot += uint32_t(part.model->objects.size());
      continue;
    }
    const PrepareCache::Entry* entry = cached[pi];
    for (size_t oi = 0; oi < part.model->objects.size(); ++oi, ++slot) {
      if (hints.only && !(*hints.only)[slot]) continue;
      const uint32_t first_chain = uint32_t(out.chains.size());
      if (entry) {
        const PreparedObject& from = entry->objects[oi];
        if (!from.lod) continue;
        const auto c = entry->chains.begin() + ptrdiff_t(from.first_chain);
        out.chains.insert(out.chains.end(), c, c + ptrdiff_t(from.chain_count));
        out.objects.push_back(from);
      } else {
        const std::optional<ObjectPose> pose = hints.poses ? (*hints.poses)[slot] : object_pose(part, oi, spec);
        PreparedObject po;
        if (!pose || !prepare_object(cam, part.model->objects[oi], *pose, spec, out.scale, po, out.chains)) continue;
        out.objects.push_back(po);
      }
      level_tables += per_object_levels;
      PreparedObject& po = out.objects.back();
      po.part = int(pi);
      po.object = int(oi);
      po.slot = slot;
      po.first_chain = first_chain;
      po.chain_count = uint32_t(out.chains.size()) - first_chain;
      po.colour_table = tables[pi];
      po.rgb555_table = out.want_rgb555 ? out.rgb555_tables.data() + pi * kColourTable : nullptr;
      if (!bounds) continue;
      // The entry's bound when it has one, else computed: this object's chains are in place.
      bounds->push_back(entry && !entry->bounds.empty() ? entry->bounds[oi]
                                                        : object_extent_bound(out, po, *hints.boxes));
    }
  }

  if (!per_object_levels) return;
  out.level_tables.resize(level_tables * kLevelTable);
  size_t k = 0;
  for (PreparedObject& po : out.objects) {
    uint8_t* t = out.level_tables.data() + k++ * kLevelTable;
    if (spec.light_model == LightModel::flat) {
      std::fill(t, t + 2048, uint8_t(std::clamp(spec.level, 0, 23)));
    } else {
      lambert_levels(cam, po.matrix, spec.light, spec.light_travels, t);
    }
    std::fill(t + 2048, t + kLevelTable, 0);
    po.level_of_normal = t;
  }
}

}  // namespace cvrsplat::render
