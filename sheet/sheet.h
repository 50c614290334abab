// cvrsplat::sheet — sprite sheets: every view of a scene in one image.
//
// A sheet has one row per facing and one column per frame (SheetSpec). Every
// cell has the same size and anchor: the union of the scene's pixel extent
// over all views of the sheet (and of their shadows when the shadow layer is
// on), so the anchor — the scene origin, the unit's ground point — sits at
// the same place in every cell and is the pivot of every frame. Views are
// rendered with all of the ViewSpec's options on a canvas that clips
// nothing, then placed; the result is the same as rendering into the cell.
//
// Layouts: grid (cells side by side, `padding` transparent pixels between
// and around them) or packed (each cell trimmed to its drawn pixels, packed
// by stb_rect_pack, never rotated; SheetCell says where each came from).
// Layers, all with the same layout: the unit (RGBA), its palette indices
// and coverage (indexed PNG), the shadow (render/shadow.h) as black at
// shadow_alpha, and the composite: the unit over its shadow.
//
// SheetBuilder splits the work for a batch: render(i) for distinct views may
// run concurrently on any threads, finish() then lays out and composes.
// The bytes of a sheet never depend on the order or the threads the views
// were rendered on. Nothing here throws; the Scene must outlive the builder.
//
// Limits, enforced before anything is allocated for what they refuse: at most
// kMaxSheetFrames columns, distinct facings, and a sheet of at most
// spec.max_size pixels a side. Two objects far apart make every cell (and so
// the sheet) huge: make() refuses what cannot fit even with 1×1 cells,
// render(i) refuses a view whose extent alone proves the sheet too large
// (before drawing it), finish() the laid-out size (before allocating it).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/result.h"
#include "render/image.h"
#include "render/render.h"
#include "render/view.h"

namespace cvrsplat::render {
class LodBoxes;      // render/extent_bound.h
class PrepareCache;  // render/prepare_cache.h
}  // namespace cvrsplat::render

namespace cvrsplat::sheet {

class FrameComposer;  // sheet/sheet_compose.h

enum class SheetLayout { grid, packed };

struct SheetSpec {
  render::ViewSpec view;  // every render option; facing and frame are set per cell, canvas/fit ignored
  std::vector<int> facings{0, 1, 2, 3, 4, 5, 6, 7};  // rows, top to bottom
  int first_frame = 0, last_frame = -1;  // columns; last −1 = the scene's last frame
  SheetLayout layout = SheetLayout::grid;
  int padding = 1;            // transparent pixels between cells and around the sheet
  bool shadow = false;        // the shadow layer (and its extent in the cell size)
  bool composite = false;     // the unit over its shadow (implies the shadow pass)
  bool indexed = false;       // keep palette indices and coverage
  // Write the RGBA layers as colour type 6 even where a palette holds every
  // pixel (`--png-rgba`; sheet/sheet_meta.h encode_layer). Pixels never change.
  bool png_rgba = false;
  uint8_t shadow_alpha = 60;  // shadow pixels: black at this alpha (INFERRED "darken by 60")
  render::Kernel kernel = render::Kernel::best;  // scalar: the unit drawn by the reference kernel (golden tests)
  // Columns composed from what moves (sheet/sheet_compose.h); false draws
  // every view alone, the reference the composed bytes are tested against.
  bool compose = true;
  int max_size = render::kDefaultMaxSize;  // largest sheet side in pixels (`--max-size`)
  bool allow_empty = false;  // write a sheet with nothing drawn instead of failing (--allow-empty)
  // Prepared objects shared with other sheets of the same models (the unit
  // catalogue); null prepares every view's objects. It must not outlive the
  // models it has seen (render/prepare_cache.h).
  render::PrepareCache* prepare_cache = nullptr;
};

// One frame of the sheet.
struct SheetCell {
  int facing = 0, frame = 0;
  int x = 0, y = 0, w = 0, h = 0;  // rectangle in the sheet
  int trim_x = 0, trim_y = 0;      // its top-left inside the cell (0, 0 unless trimmed)
  bool trimmed = false;
};

struct Sheet {
  render::Canvas cell;      // size of every cell and the anchor (pivot) inside it
  int width = 0, height = 0;
  std::vector<int> facings, frames;
  std::vector<SheetCell> cells;  // row-major: facings × frames
  render::ImageRgba8 rgba;               // the unit
  render::ImageU8 index, coverage;       // with spec.indexed
  render::ImageRgba8 shadow, composite;  // with spec.shadow / spec.composite
  render::PaletteRgb palette{};
};

// Frames first..last of the sheet for SCENE, or an empty list when the
// range is outside the scene's frames (the range is clamped to them).
std::vector<int> sheet_frames(const render::Scene& scene, const SheetSpec& spec);

// A file may declare any FRAME_COUNTER (one of 67 million was found by
// fuzzing), and a sheet has a column per frame: sheets of more columns than
// this are refused before anything is allocated for them.
inline constexpr int kMaxSheetFrames = 4096;
// An error naming the frame count and the way out (a frame range) when the
// sheet would have more than kMaxSheetFrames columns.
core::Status check_sheet_frames(const render::Scene& scene, const SheetSpec& spec);

class SheetBuilder {
 public:
  // An Error, with nothing allocated, when the spec breaks a limit above
  // (too many frame columns, a facing twice, a sheet over max_size at any
  // cell size) or a facing is outside 0..7.
  static core::Result<std::unique_ptr<SheetBuilder>> make(const render::Scene& scene, const SheetSpec& spec);
  ~SheetBuilder();
  SheetBuilder(const SheetBuilder&) = delete;
  SheetBuilder& operator=(const SheetBuilder&) = delete;

  int views() const;  // facings × frames; 0 when the frame range is empty
  // 0 <= view < views(); distinct views may run concurrently. An Error when
  // the view's extent makes the sheet larger than max_size (nothing drawn).
  core::Status render(int view);
  // After every view was rendered once; an Error when one was not (or
  // failed), or when the laid-out sheet is larger than max_size.
  core::Result<Sheet> finish();

 private:
  struct ViewOut;
  struct Admitted;
  SheetBuilder(const render::Scene& scene, const SheetSpec& spec);
  core::Status admit(const render::PixelBox& box, bool record);
  const render::Scene& scene_;
  SheetSpec spec_;
  std::vector<int> frames_;
  std::vector<std::unique_ptr<ViewOut>> out_;
  std::unique_ptr<const render::LodBoxes> boxes_;  // for extent_bound (render/extent_bound.h)
  std::unique_ptr<FrameComposer> composer_;  // with spec.compose and more than one column
  const ViewOut& view_out(size_t view) const;  // a copied column's is its source's
  core::Status draw_alone(const render::ViewSpec& spec, const render::Canvas& cell, render::PreparedView& pv,
                          ViewOut& out);
  std::unique_ptr<Admitted> admitted_;     // what the views drawn so far prove of the sheet
};

// All views on the calling thread; the errors of SheetBuilder.
core::Result<Sheet> make_sheet(const render::Scene& scene, const SheetSpec& spec);

// The cells' placement for the given cell size and trimmed boxes (in cell
// coordinates, one per cell; empty boxes allowed): grid or packed.
void layout_sheet(SheetLayout layout, int padding, const render::Canvas& cell,
                  const std::vector<render::PixelBox>& trims, Sheet& sheet);

}  // namespace cvrsplat::sheet
