#include "sheet/sheet_compose.h"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <optional>

#include "render/stage_stats.h"

namespace cvrsplat::sheet {

using render::Canvas;
using render::Frame;
using render::ImageU16;
using render::Kernel;
using render::LodBoxes;
using render::ObjectPose;
using render::PixelBox;
using render::PreparedObject;
using render::PreparedView;
using render::Scene;
using render::ScenePart;
using render::Stage;
using render::StageTimer;
using render::ViewSpec;

namespace {

constexpr uint16_t kNoRun = 0xFFFF;  // rank of a pixel nothing has drawn

using Poses = std::vector<std::optional<ObjectPose>>;

// One entry per slot (prepare.h), at SPEC's frame.
Poses poses_of(const Scene& scene, const ViewSpec& spec) {
  Poses out;
  for (const ScenePart& part : scene.parts)
    if (part.model)
      for (size_t oi = 0; oi < part.model->objects.size(); ++oi) out.push_back(render::object_pose(part, oi, spec));
  return out;
}

// Bit for bit: float == would take −0 for 0 (and NaN for unequal to itself),
// and a pose is "the same" only when every later computation is.
bool same_pose(const std::optional<ObjectPose>& a, const std::optional<ObjectPose>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || std::memcmp(&*a, &*b, sizeof(ObjectPose)) == 0;
}

bool same_poses(const Poses& a, const Poses& b) {
  for (size_t s = 0; s < a.size(); ++s)
    if (!same_pose(a[s], b[s])) return false;
  return true;
}

// Draws objects [first, last) of VIEW (one run, number RUN) into F, merged by
// key with what F holds: where the pixel's winner comes from a later run,
// its depth is raised by one for this draw, so that a voxel of equal depth
// (earlier in the stream) wins the strict test; afterwards a pixel whose
// depth changed was written by this run and takes its rank, and a raised one
// that was not written is lowered back. A drawn depth is at most 0xFFFE, so
// raising never wraps. BOX (canvas pixels) holds every pixel the run plots.
void draw_run(PreparedView& view, size_t first, size_t last, const PixelBox& box, uint16_t run, Frame& f,
              ImageU16& rank, Kernel kernel) {
  if (box.empty()) return;
  thread_local std::vector<uint16_t> before;
  thread_local std::vector<PreparedObject> subset;
  const int w = box.x1 - box.x0 + 1;
  before.resize(size_t(w) * size_t(box.y1 - box.y0 + 1));
  uint16_t* b = before.data();
  for (int y = box.y0; y <= box.y1; ++y) {
    uint16_t* d = f.depth.row(y) + box.x0;
    const uint16_t* r = rank.row(y) + box.x0;
    for (int x = 0; x < w; ++x) {
      d[x] = uint16_t(d[x] + (r[x] != kNoRun && r[x] > run));
      *b++ = d[x];
    }
  }
  subset.assign(view.objects.begin() + ptrdiff_t(first), view.objects.begin() + ptrdiff_t(last));
  std::swap(view.objects, subset);
  render::splat_into(view, f, kernel);
  std::swap(view.objects, subset);
  b = before.data();
  for (int y = box.y0; y <= box.y1; ++y) {
    uint16_t* d = f.depth.row(y) + box.x0;
    uint16_t* r = rank.row(y) + box.x0;
    for (int x = 0; x < w; ++x, ++b) {
      if (d[x] != *b)
        r[x] = run;
      else if (r[x] != kNoRun && r[x] > run)
        --d[x];
    }
  }
}

}  // namespace

struct FrameComposer::Row {
  std::once_flag once;
  bool ok = false;
  Canvas canvas;
  Frame base;                        // the still objects: index, depth (and rgb555)
  ImageU16 rank;                     // the run of each pixel's winner
  std::vector<PreparedView> moving;  // per source column: its moving objects on the canvas
  std::vector<std::vector<PixelBox>> bounds;  // per source column: each moving object's bound
};

FrameComposer::FrameComposer(const Scene& scene, const ViewSpec& spec, const std::vector<int>& facings,
                             const std::vector<int>& frames, const LodBoxes& boxes, Kernel kernel,
                             render::PrepareCache* cache)
    : scene_(scene), spec_(spec), facings_(facings), frames_(frames), boxes_(boxes), kernel_(kernel), cache_(cache) {
  ViewSpec s = spec_;
  int distinct = 0;
  for (size_t c = 0; c < frames_.size(); ++c) {
    s.frame = frames_[c];
    poses_.push_back(poses_of(scene_, s));
    int src = int(c);
    for (size_t e = 0; e < c; ++e)
      if (source_[e] == int(e) && same_poses(poses_[e], poses_[c])) {
        src = int(e);
        break;
      }
    source_.push_back(src);
    distinct += src == int(c);
  }
  if (frames_.empty()) return;
  const size_t slots = poses_[0].size();
  moving_.assign(slots, 0);
  for (size_t c = 1; c < poses_.size(); ++c)
    for (size_t i = 0; i < slots; ++i) moving_[i] |= !same_pose(poses_[0][i], poses_[c][i]);
  still_.resize(slots);
  run_.resize(slots);
  bool any_still = false, any_moving = false;
  size_t run = 0;
  for (size_t i = 0; i < slots; ++i) {
    still_[i] = !moving_[i];
    if (i > 0 && moving_[i] != moving_[i - 1]) ++run;
    run_[i] = uint16_t(std::min<size_t>(run, kNoRun));
    any_still |= still_[i] && poses_[0][i].has_value();
    any_moving |= bool(moving_[i]);
  }
  active_ = distinct > 1 && any_still && any_moving && run < kNoRun;
  for (size_t r = 0; r < facings_.size(); ++r) rows_.push_back(std::make_unique<Row>());
}

FrameComposer::~FrameComposer() = default;

namespace {

// The anchor-relative bound of each object of a view (object_extent_bound,
// as prepare_view hands them: from the PrepareCache when its objects came
// from there), into OUT; false when one cannot be bounded. Bounds do not
// depend on the canvas (positions are prepared in the scratch window), so a
// row takes them once, on the cell, for its setup and for every draw.
bool object_bounds(const std::vector<std::optional<PixelBox>>& bounds, std::vector<PixelBox>& out, PixelBox& all) {
  out.clear();
  for (const std::optional<PixelBox>& b : bounds) {
    if (!b) return false;
    out.push_back(*b);
    all.add(*b);
  }
  return true;
}

// The runs of VIEW's objects (consecutive objects of one run) with the box
// of the canvas pixels each plots (BOUNDS: one per object, object_bounds),
// clipped to the canvas; calls FN(first, last, box, run) in stream order.
template <class Fn>
void each_run(const PreparedView& view, const std::vector<PixelBox>& bounds, const std::vector<uint16_t>& run_of,
              Fn&& fn) {
  const Canvas& c = view.canvas;
  size_t first = 0;
  PixelBox box;
  for (size_t i = 0; i < view.objects.size(); ++i) {
    const PreparedObject& o = view.objects[i];
    const PixelBox& b = bounds[i];
    if (!b.empty()) box.add(PixelBox{b.x0 + c.ax, b.y0 + c.ay, b.x1 + c.ax, b.y1 + c.ay});
    const bool last = i + 1 == view.objects.size() || run_of[view.objects[i + 1].slot] != run_of[o.slot];
    if (!last) continue;
    if (!box.empty()) {
      box = PixelBox{std::max(box.x0, 0), std::max(box.y0, 0), std::min(box.x1, c.width - 1),
                     std::min(box.y1, c.height - 1)};
    }
    fn(first, i + 1, box, run_of[o.slot]);
    first = i + 1;
    box = PixelBox{};
  }
}

}  // namespace

FrameComposer::Row* FrameComposer::row_state(int r) {
  Row& row = *rows_[size_t(r)];
  std::call_once(row.once, [&] {
    const StageTimer prepare(Stage::prepare);
    ViewSpec s = spec_;
    s.facing = facings_[size_t(r)];
    s.frame = frames_[0];
    const Canvas cell = render::game_cell(s.zoom);
    PreparedView still;
    std::vector<std::optional<PixelBox>> bounds;
    render::prepare_view(scene_, s, cell, still, {&still_, &poses_[0], cache_, &boxes_, &bounds});
    std::vector<PixelBox> still_bounds;
    PixelBox all;
    if (!object_bounds(bounds, still_bounds, all)) return;
    row.moving.resize(frames_.size());
    row.bounds.resize(frames_.size());
    for (size_t c = 0; c < frames_.size(); ++c) {
      if (source_[c] != int(c)) continue;
      s.frame = frames_[c];
      render::prepare_view(scene_, s, cell, row.moving[c], {&moving_, &poses_[c], cache_, &boxes_, &bounds});
      if (!object_bounds(bounds, row.bounds[c], all)) return;
    }
    // One canvas for the row that clips nothing in any column (extent_bound.h).
    row.canvas = render::tight_canvas(all);
    render::retarget_view(still, row.canvas);
    for (PreparedView& v : row.moving) render::retarget_view(v, row.canvas);
    const bool material = still.want_rgb555;
    render::clear_frame(row.canvas, material, row.base);
    row.rank.resize(row.canvas.width, row.canvas.height);
    row.rank.fill(kNoRun);
    each_run(still, still_bounds, run_, [&](size_t first, size_t last, const PixelBox& box, uint16_t run) {
      draw_run(still, first, last, box, run, row.base, row.rank, kernel_);
    });
    row.ok = true;
  });
  return &row;
}

bool FrameComposer::render(int r, int column, Frame& out, unsigned outputs) {
  Row* row = row_state(r);
  if (!row->ok) return false;
  const StageTimer resolve(Stage::resolve);
  // Only this column's render() touches its moving view.
  PreparedView& moving = row->moving[size_t(column)];
  thread_local ImageU16 rank;
  rank = row->rank;
  out.canvas = row->canvas;
  out.clip = {};
  out.index = row->base.index;
  out.depth = row->base.depth;
  if (moving.want_rgb555) out.rgb555 = row->base.rgb555;
  each_run(moving, row->bounds[size_t(column)], run_,
           [&](size_t first, size_t last, const PixelBox& box, uint16_t run) {
             draw_run(moving, first, last, box, run, out, rank, kernel_);
           });
  render::resolve_frame(scene_.rgb(), moving.want_rgb555, out, outputs);
  render::count_views(1, 0);
  moving = PreparedView{};  // drawn once
  row->bounds[size_t(column)] = {};
  return true;
}

}  // namespace cvrsplat::sheet
