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
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/result.h"
#include "render/image.h"
#include "render/render.h"
#include "render/view.h"

namespace cvrsplat::render {
class LodBoxes;  // render/extent_bound.h
}  // namespace cvrsplat::render

namespace cvrsplat::sheet {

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
  uint8_t shadow_alpha = 60;  // shadow pixels: black at this alpha (INFERRED "darken by 60")
  render::Kernel kernel = render::Kernel::best;  // scalar: the unit drawn by the reference kernel (golden tests)
  bool allow_empty = false;  // write a sheet with nothing drawn instead of failing (--allow-empty)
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
  SheetBuilder(const render::Scene& scene, const SheetSpec& spec);
  ~SheetBuilder();
  SheetBuilder(const SheetBuilder&) = delete;
  SheetBuilder& operator=(const SheetBuilder&) = delete;

  int views() const;       // facings × frames; 0 when the frame range is empty
  void render(int view);   // 0 <= view < views(); distinct views may run concurrently
  Sheet finish();          // after every view was rendered once

 private:
  struct ViewOut;
  const render::Scene& scene_;
  SheetSpec spec_;
  std::vector<int> frames_;
  std::vector<std::unique_ptr<ViewOut>> out_;
  std::unique_ptr<const render::LodBoxes> boxes_;  // for extent_bound (render/extent_bound.h)
};

// All views on the calling thread.
Sheet make_sheet(const render::Scene& scene, const SheetSpec& spec);

// The cells' placement for the given cell size and trimmed boxes (in cell
// coordinates, one per cell; empty boxes allowed): grid or packed.
void layout_sheet(SheetLayout layout, int padding, const render::Canvas& cell,
                  const std::vector<render::PixelBox>& trims, Sheet& sheet);

}  // namespace cvrsplat::sheet
