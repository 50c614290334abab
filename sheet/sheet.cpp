#include "sheet/sheet.h"

#include <algorithm>
#include <climits>
#include <cstring>
#include <mutex>
#include <optional>
#include <utility>

#include "render/extent_bound.h"
#include "sheet/sheet_compose.h"
#include "render/shadow.h"
#include "render/stage_stats.h"

namespace cvrsplat::sheet {

using render::Stage;
using render::StageTimer;

// One rendered view on its own canvas: the canvas is the view's extent (or
// a bound of it) plus one column and row, so the game's edge rule
// (engine-render §3) clips nothing and placing it in the cell equals
// rendering into the cell.
struct SheetBuilder::ViewOut {
  render::PixelBox box, shadow_box;  // anchor-relative extents
  bool box_is_coverage = false;      // box is the unit's drawn pixels' box (coverage_box), not a larger extent
  render::Frame unit;
  render::Frame shadow;
};

// What the exact extents of the views drawn so far prove about the sheet
// (guarded: views run concurrently). Grid: the cell holds their union.
// Packed: every trimmed cell holds its view's box, so the packed area is at
// least the sum of the boxes' areas (each with its padding).
struct SheetBuilder::Admitted {
  std::mutex mu;
  render::PixelBox cell;
  int64_t area = 0;
};

namespace {

// The per-thread preparation storage: views of one scene reuse it.
render::PreparedView& scratch() {
  thread_local render::PreparedView view;
  return view;
}

// Where a frame's pixels go in the sheet: frame pixel (x, y) of the rectangle
// [x0, x1) × [y0, y1) lands on sheet pixel (x + dx, y + dy). The rectangle is
// the frame clipped to the cell and to the cell's sheet rectangle (its trim
// when packed), so the copies below test only coverage: one range per frame
// instead of a bounds test per pixel (those lambdas were ~5 % of a units job).
struct Placement {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  int dx = 0, dy = 0;
};

Placement place(const render::Frame& f, const render::Canvas& cell, const SheetCell& c) {
  // frame → cell: + (cell.ax − f.ax); cell → sheet: − trim + (c.x, c.y).
  const int fx = cell.ax - f.canvas.ax, fy = cell.ay - f.canvas.ay;
  Placement p;
  p.x0 = std::max({0, -fx, c.trim_x - fx});
  p.x1 = std::min({f.canvas.width, cell.width - fx, c.trim_x + c.w - fx});
  p.y0 = std::max({0, -fy, c.trim_y - fy});
  p.y1 = std::min({f.canvas.height, cell.height - fy, c.trim_y + c.h - fy});
  p.dx = fx - c.trim_x + c.x;
  p.dy = fy - c.trim_y + c.y;
  return p;
}

// A frame row into a row of a new sheet layer. Each sheet pixel lies in at
// most one cell's placement and a new layer is zero (render/image.h), and a
// frame's RGBA, index and coverage are zero where it drew nothing
// (render.h): so the covered select of those layers is a plain copy of the
// row, written once, instead of a read, a test and a store per pixel.
template <class T>
void copy_into_zero(const T* src, T* dst, int n) {
  std::memcpy(static_cast<void*>(dst), src, size_t(n) * sizeof(T));
}

// DST[k] = SRC[k] (or VALUE) where COV[k] is set, for k < N.
template <class T>
void copy_row(const uint8_t* cov, const T* src, T* dst, int n) {
  for (int k = 0; k < n; ++k) dst[k] = cov[k] ? src[k] : dst[k];
}
template <class T>
void select_row(const uint8_t* cov, T value, T* dst, int n) {
  for (int k = 0; k < n; ++k) dst[k] = cov[k] ? value : dst[k];
}

// The box, in cell coordinates, of F's covered pixels that lie in the cell:
// per row only the first and last covered pixel (a box per pixel through
// PixelBox::add cost ~2 % of a units job).
render::PixelBox covered_in_cell(const render::Frame& f, const render::Canvas& cell) {
  render::PixelBox box;
  const int dx = cell.ax - f.canvas.ax, dy = cell.ay - f.canvas.ay;  // cell = frame + (dx, dy)
  const int x_lo = std::max(0, -dx), x_hi = std::min(f.canvas.width, cell.width - dx);
  for (int y = 0; y < f.canvas.height && x_lo < x_hi; ++y) {
    const int cy = y + dy;
    if (cy < 0 || cy >= cell.height) continue;
    const uint8_t* row = f.coverage.row(y);
    int a = x_lo;
    while (a < x_hi && !row[a]) ++a;
    if (a == x_hi) continue;
    int b = x_hi - 1;
    while (!row[b]) --b;
    box.add(a + dx, cy);
    box.add(b + dx, cy);
  }
  return box;
}

// The clamped range first..last (empty when last < first). A view's frame
// is an int: frames past INT_MAX of a 32-bit FRAME_COUNTER are not columns.
std::pair<int, int> frame_range(const render::Scene& scene, const SheetSpec& spec) {
  const int n = int(std::min<int64_t>(render::scene_frames(scene), INT_MAX));
  const int first = std::max(spec.first_frame, 0);
  const int last = spec.last_frame < 0 ? n - 1 : std::min(spec.last_frame, n - 1);
  return {first, last};
}

// The number of columns sheet_frames would give, without listing them.
int sheet_frame_count(const render::Scene& scene, const SheetSpec& spec) {
  const auto [first, last] = frame_range(scene, spec);
  return last < first ? 0 : last - first + 1;
}

// The grid sheet of COLS × ROWS cells of W × H (layout_sheet's formula),
// in 64 bits: far-apart objects make cells of any size.
std::pair<int64_t, int64_t> grid_size(int64_t cols, int64_t rows, int64_t w, int64_t h, int pad) {
  return {pad + cols * (w + pad), pad + rows * (h + pad)};
}

}  // namespace

core::Status check_sheet_frames(const render::Scene& scene, const SheetSpec& spec) {
  const int n = sheet_frame_count(scene, spec);
  if (n <= kMaxSheetFrames) return core::Ok{};
  return core::make_error(core::ErrorKind::limit, {},
                          "the sheet would have " + std::to_string(n) + " frame columns (the scene declares " +
                              std::to_string(render::scene_frames(scene)) + " frames); at most " +
                              std::to_string(kMaxSheetFrames) + ": choose a range with --frames A-B");
}

std::vector<int> sheet_frames(const render::Scene& scene, const SheetSpec& spec) {
  const auto [first, last] = frame_range(scene, spec);
  std::vector<int> out;
  for (int f = first; f <= last; ++f) out.push_back(f);
  return out;
}

core::Result<std::unique_ptr<SheetBuilder>> SheetBuilder::make(const render::Scene& scene,
                                                               const SheetSpec& spec) {
  CVRSPLAT_RETURN_IF_ERROR(check_sheet_frames(scene, spec));
  // A facing twice would draw a row the metadata cannot name apart (frame
  // names are NAME_FACING_FRAME): the PNG and its JSON would disagree.
  bool seen[8] = {};
  for (int f : spec.facings) {
    const std::string facing = "facing " + std::to_string(f);
    if (f < 0 || f > 7) return core::make_error(core::ErrorKind::usage, {}, facing + " is outside 0..7");
    if (seen[f]) return core::make_error(core::ErrorKind::usage, {}, facing + " is given twice");
    seen[f] = true;
  }
  // Even 1×1 cells must fit (a grid of frames × facings; packed cells take
  // at least as much area).
  const int pad = std::max(spec.padding, 0);
  const auto [w, h] = grid_size(sheet_frame_count(scene, spec), int64_t(spec.facings.size()), 1, 1, pad);
  if (spec.layout == SheetLayout::grid)
    CVRSPLAT_RETURN_IF_ERROR(render::check_image_size("the sheet", w, h, spec.max_size));
  return std::unique_ptr<SheetBuilder>(new SheetBuilder(scene, spec));
}

SheetBuilder::SheetBuilder(const render::Scene& scene, const SheetSpec& spec)
    : scene_(scene), spec_(spec), frames_(sheet_frames(scene, spec)),
      boxes_(render::timed(Stage::prepare,
                           [&] {
                             return std::make_unique<const render::LodBoxes>(scene, &spec.view, spec.prepare_cache);
                           })),
      admitted_(std::make_unique<Admitted>()) {
  if (spec_.composite) spec_.shadow = true;
  spec_.view.canvas.reset();
  spec_.view.fit = false;
  out_.resize(size_t(views()));
  if (spec_.compose && frames_.size() > 1)
    composer_ = render::timed(Stage::prepare, [&] {
      return std::make_unique<FrameComposer>(scene_, spec_.view, spec_.facings, frames_, *boxes_, spec_.kernel,
                                             spec_.prepare_cache);
    });
}

SheetBuilder::~SheetBuilder() = default;

int SheetBuilder::views() const { return int(spec_.facings.size() * frames_.size()); }

// Whether the sheet can still fit with a view of exact extent BOX beside the
// views recorded so far; RECORD: BOX is a drawn view's whole extent (unit and
// shadow), added to what the next views are judged against.
core::Status SheetBuilder::admit(const render::PixelBox& box, bool record) {
  const int pad = std::max(spec_.padding, 0);
  const int64_t bw = box.empty() ? 1 : int64_t(box.x1) - box.x0 + 1;
  const int64_t bh = box.empty() ? 1 : int64_t(box.y1) - box.y0 + 1;
  std::lock_guard<std::mutex> lock(admitted_->mu);
  if (spec_.layout == SheetLayout::grid) {
    render::PixelBox cell = admitted_->cell;
    cell.add(box);
    const int64_t cw = cell.empty() ? 1 : cell.x1 - int64_t(cell.x0) + 1;
    const int64_t ch = cell.empty() ? 1 : cell.y1 - int64_t(cell.y0) + 1;
    const auto [w, h] = grid_size(int64_t(frames_.size()), int64_t(spec_.facings.size()), cw, ch, pad);
    if (auto st = render::check_image_size("the sheet", w, h, spec_.max_size); !st) return st;
    if (record) admitted_->cell = cell;
    return core::Ok{};
  }
  // Packed: the sheet is pad + the strip, the strip at least as wide and
  // tall as each cell plus its padding, and of at least their total area.
  // A trimmed cell is the drawn pixels' box, which is the extent except where
  // depth overflow hides voxels (extent_bound.h): only such a hostile file
  // can be judged on a box larger than its trim.
  if (auto st = render::check_image_size("a packed sheet cell", 2 * pad + bw, 2 * pad + bh, spec_.max_size); !st)
    return st;
  const int64_t sum = admitted_->area + (bw + pad) * (bh + pad);
  const int64_t side = std::max<int64_t>(spec_.max_size - pad, 0);
  if (sum > side * side)
    return core::make_error(core::ErrorKind::limit, {},
                            "the packed sheet would need at least " + std::to_string(sum) +
                                " px of cells, over the limit of " + std::to_string(spec_.max_size) +
                                " px a side (--max-size raises it)");
  if (record) admitted_->area = sum;
  return core::Ok{};
}

core::Status SheetBuilder::draw_alone(const render::ViewSpec& s, const render::Canvas& cell,
                                      render::PreparedView& pv, ViewOut& out) {
  std::optional<StageTimer> prepare(std::in_place, Stage::prepare);
  thread_local std::vector<std::optional<render::PixelBox>> bounds;
  render::prepare_view(scene_, s, cell, pv, {.cache = spec_.prepare_cache, .boxes = boxes_.get(), .bounds = &bounds});
  // One pass over the voxels when the extent can be bounded: on a canvas
  // that provably clips nothing the drawn pixels' box is the extent
  // (extent_bound.h), and the cell places frames by their anchors, so a
  // larger canvas changes no pixel. Otherwise the extent walk sizes it.
  // extent_bound is the union of the objects' bounds, which prepare_view
  // handed over (from the PrepareCache when the objects came from there).
  std::optional<render::PixelBox> bound = render::extent_bound(bounds);
  render::PixelBox canvas_box = bound ? *bound : render::view_extent(pv);
  // Before drawing: a view that proves the sheet too large is refused. The
  // bound may exceed the extent, so only the exact extent can refuse.
  if (!admit(canvas_box, false).ok()) {
    bound.reset();
    canvas_box = render::view_extent(pv);
    if (auto st = admit(canvas_box, false); !st) return st;
  }
  render::retarget_view(pv, render::tight_canvas(canvas_box));  // equals preparing again (prepare.h)
  prepare.reset();
  render::count_views(1, 0);
  render::draw_prepared(pv, scene_.rgb(), out.unit, render::kOutIndex | render::kOutRgba, spec_.kernel);
  out.box = bound ? render::coverage_box(out.unit) : canvas_box;
  out.box_is_coverage = bound.has_value();
  return core::Ok{};
}

const SheetBuilder::ViewOut& SheetBuilder::view_out(size_t view) const {
  if (out_[view]) return *out_[view];
  const size_t columns = frames_.size(), column = view % columns;
  return *out_[view - column + size_t(composer_->source(int(column)))];
}

core::Status SheetBuilder::render(int view) {
  const int row = int(size_t(view) / frames_.size()), column = int(size_t(view) % frames_.size());
  if (composer_ && composer_->source(column) != column) {  // the same poses: finish() takes the source's
    render::count_views(0, 1);
    return core::Ok{};
  }
  auto out = std::make_unique<ViewOut>();
  render::ViewSpec s = spec_.view;
  s.facing = spec_.facings[size_t(row)];
  s.frame = frames_[size_t(column)];
  render::PreparedView& pv = scratch();
  const render::Canvas cell = render::game_cell(s.zoom);

  if (composer_ && composer_->active() &&
      composer_->render(row, column, out->unit, render::kOutIndex | render::kOutRgba)) {
    out->box = render::coverage_box(out->unit);  // the row's canvas clips nothing (sheet_compose.h)
    out->box_is_coverage = true;
  } else if (auto st = draw_alone(s, cell, pv, *out); !st) {
    return st;
  }
  // Kept until finish(): only what the layers use.
  out->unit.depth = render::ImageU16{};
  out->unit.rgb555 = render::ImageU16{};

  if (spec_.shadow) {
    std::optional<StageTimer> prepare(std::in_place, Stage::prepare);
    render::prepare_shadow(scene_, s, cell, pv);
    out->shadow_box = render::view_extent(pv);
    if (auto st = admit(out->shadow_box, false); !st) return st;
    render::retarget_view(pv, render::tight_canvas(out->shadow_box));
    prepare.reset();
    const StageTimer splat(Stage::splat);
    render::draw_shadow(pv, out->shadow);
    out->shadow.index = render::ImageU8{};
    out->shadow.depth = render::ImageU16{};
  }
  // The packed area counts the view once: its trimmed cell holds both boxes.
  render::PixelBox both = out->box;
  both.add(out->shadow_box);
  if (auto st = admit(both, true); !st) return st;
  out_[size_t(view)] = std::move(out);
  return core::Ok{};
}

core::Result<Sheet> SheetBuilder::finish() {
  const StageTimer layout(Stage::layout);
  for (size_t i = 0; i < out_.size(); ++i) {
    const int column = int(i % frames_.size());
    const bool copied = composer_ && composer_->source(column) != column;  // view_out() takes its source's
    if (!out_[i] && !copied)
      return core::make_error(core::ErrorKind::usage, {}, "view " + std::to_string(i) + " was not rendered");
  }
  Sheet sheet;
  sheet.facings = spec_.facings;
  sheet.frames = frames_;
  sheet.palette = scene_.rgb();
  render::PixelBox all;
  for (size_t i = 0; i < out_.size(); ++i) {
    all.add(view_out(i).box);
    all.add(view_out(i).shadow_box);
  }
  sheet.cell = all.empty() ? render::Canvas{1, 1, 0, 0}
                           : render::Canvas{all.x1 - all.x0 + 1, all.y1 - all.y0 + 1, -all.x0, -all.y0};
  const render::Canvas& cell = sheet.cell;

  // Trim boxes in cell coordinates: the pixels any layer draws. The cell
  // holds every view's box, so a box that is the coverage's needs no scan.
  std::vector<render::PixelBox> trims(out_.size());
  for (size_t i = 0; i < out_.size(); ++i) {
    const ViewOut& v = view_out(i);
    if (!v.box_is_coverage)
      trims[i].add(covered_in_cell(v.unit, cell));
    else if (!v.box.empty())
      trims[i] = render::PixelBox{v.box.x0 + cell.ax, v.box.y0 + cell.ay, v.box.x1 + cell.ax, v.box.y1 + cell.ay};
    if (spec_.shadow) trims[i].add(covered_in_cell(v.shadow, cell));
  }
  layout_sheet(spec_.layout, spec_.padding, cell, trims, sheet);
  CVRSPLAT_RETURN_IF_ERROR(render::check_image_size("the sheet", sheet.width, sheet.height, spec_.max_size));

  const int W = sheet.width, H = sheet.height;
  sheet.rgba = render::ImageRgba8(W, H);
  if (spec_.indexed) {
    sheet.index = render::ImageU8(W, H);
    sheet.coverage = render::ImageU8(W, H);
  }
  if (spec_.shadow) sheet.shadow = render::ImageRgba8(W, H);
  if (spec_.composite) sheet.composite = render::ImageRgba8(W, H);
  const render::Rgba8 shade{0, 0, 0, spec_.shadow_alpha};

  // The unit, index and coverage layers are copied row by row
  // (copy_into_zero); the shadow and composite layers, drawn in two passes,
  // select by coverage.
  for (size_t i = 0; i < out_.size(); ++i) {
    const ViewOut& v = view_out(i);
    const SheetCell& c = sheet.cells[i];
    if (spec_.shadow) {
      const Placement p = place(v.shadow, cell, c);
      for (int y = p.y0; y < p.y1; ++y) {
        const int n = p.x1 - p.x0, to = p.x0 + p.dx;
        const uint8_t* cov = v.shadow.coverage.row(y) + p.x0;
        select_row(cov, shade, sheet.shadow.row(y + p.dy) + to, n);
        if (spec_.composite) select_row(cov, shade, sheet.composite.row(y + p.dy) + to, n);
      }
    }
    const Placement p = place(v.unit, cell, c);
    for (int y = p.y0; y < p.y1; ++y) {
      const int n = p.x1 - p.x0, to = p.x0 + p.dx;
      const uint8_t* cov = v.unit.coverage.row(y) + p.x0;
      const render::Rgba8* src = v.unit.rgba.row(y) + p.x0;
      copy_into_zero(src, sheet.rgba.row(y + p.dy) + to, n);
      // The game draws the unit over its own shadow (engine-details §4).
      if (spec_.composite) copy_row(cov, src, sheet.composite.row(y + p.dy) + to, n);
      if (spec_.indexed) {
        copy_into_zero(v.unit.index.row(y) + p.x0, sheet.index.row(y + p.dy) + to, n);
        copy_into_zero(cov, sheet.coverage.row(y + p.dy) + to, n);
      }
    }
  }
  return sheet;
}

core::Result<Sheet> make_sheet(const render::Scene& scene, const SheetSpec& spec) {
  CVRSPLAT_TRY(b, SheetBuilder::make(scene, spec));
  for (int i = 0; i < b->views(); ++i) CVRSPLAT_RETURN_IF_ERROR(b->render(i));
  return b->finish();
}

}  // namespace cvrsplat::sheet
