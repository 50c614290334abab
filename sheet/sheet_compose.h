// cvrsplat::sheet — a sheet's frames composed from what moves.
//
// A pixel's winner is the voxel of smallest key (depth, stream position):
// the game's strictly-less depth test in stream order keeps the first voxel
// of the least depth (engine-render §2). A minimum does not depend on the
// order it is taken in, so the objects of a view may be drawn in groups and
// merged, provided ties are broken by stream position, not by draw order.
//
// FrameComposer plans a sheet once: an object slot (render/prepare.h) is still when
// its pose (object_pose) is the same in every column, and the slots fall
// into runs of consecutive still or moving slots, numbered in stream order.
// Per facing row the still objects are drawn once into a base frame that
// also keeps, per pixel, the run of its winner; each column then starts from
// a copy of the base and draws only the moving runs, each merged by key: a
// run's voxel beats the pixel's winner when nearer, or equally near and
// from an earlier run (done by raising such pixels' depth by one for the
// run's draw, then lowering the ones it did not write). Columns whose poses
// equal an earlier column's are the same view and are not drawn at all
// (source()). The bytes equal drawing each view alone on every target;
// tests/test_sheet_compose.cpp compares every real file and unit sheets.
//
// A row whose views cannot be bounded (render/extent_bound.h) is not composed:
// render() returns false and the caller draws its views one by one.
// render() for distinct columns may run concurrently; the first call of a
// row builds its base (the others of that row wait for it).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "render/extent_bound.h"
#include "render/render.h"

namespace cvrsplat::sheet {

class FrameComposer {
 public:
  // FACINGS are the rows and FRAMES the columns of the sheet; SPEC's facing
  // and frame are set per view. SCENE, BOXES and CACHE (may be null,
  // render/prepare_cache.h) must outlive the composer.
  FrameComposer(const render::Scene& scene, const render::ViewSpec& spec, const std::vector<int>& facings,
                const std::vector<int>& frames, const render::LodBoxes& boxes, render::Kernel kernel,
                render::PrepareCache* cache = nullptr);
  ~FrameComposer();
  FrameComposer(const FrameComposer&) = delete;
  FrameComposer& operator=(const FrameComposer&) = delete;

  // Whether rows are composed: more than one distinct column, and some
  // object that stays still beside one that moves.
  bool active() const { return active_; }
  // The first column whose poses equal COLUMN's: its views are the same.
  int source(int column) const { return source_[size_t(column)]; }
  // Draws column COLUMN (a source column) of row ROW into OUT on the row's
  // canvas, resolved to OUTPUTS; false when the row is not composed.
  bool render(int row, int column, render::Frame& out, unsigned outputs);

 private:
  struct Row;
  Row* row_state(int row);

  const render::Scene& scene_;
  render::ViewSpec spec_;
  std::vector<int> facings_, frames_;
  const render::LodBoxes& boxes_;
  render::Kernel kernel_;
  render::PrepareCache* cache_;
  bool active_ = false;
  std::vector<int> source_;
  std::vector<uint8_t> moving_, still_;  // per slot: flags for prepare_view's ONLY
  std::vector<uint16_t> run_;            // per slot: its run in stream order
  // Per column, per slot: object_pose at the column's frame (prepare_view takes them).
  std::vector<std::vector<std::optional<render::ObjectPose>>> poses_;
  std::vector<std::unique_ptr<Row>> rows_;
};

}  // namespace cvrsplat::sheet
