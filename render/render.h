// cvrsplat::render — drawing one view of a scene the way the game does.
//
// render_view prepares the view (render/prepare.h), clears the frame, runs
// the splat kernel (render/splat.h) and resolves the colour outputs. The
// indexed buffer holds palette indices; coverage says which pixels were
// drawn (index 0 can be a drawn pixel under faction tables, so never test
// index 0). Depth is the game's 16-bit value, 0xFFFF where nothing was drawn.
// RGBA8 and X1R5G5B5 are filled when asked for: palette path = the scene
// palette of the index, material path = the kernel's X1R5G5B5 widened as
// (v<<3)|(v>>2). A Frame and a PreparedView passed back in are reused: a view
// allocates only when a buffer has to grow. Nothing here throws.
#pragma once

#include <cstdint>
#include <span>

#include "core/result.h"
#include "render/image.h"
#include "render/prepare.h"
#include "render/splat.h"
#include "render/view.h"

namespace cvrsplat::render {

enum Outputs : unsigned { kOutIndex = 0, kOutRgba = 1, kOutRgb555 = 2, kOutAll = 3 };

struct Frame {
  Canvas canvas;
  ImageU8 index;     // palette index (0 where not drawn)
  ImageU8 coverage;  // 1 = drawn, 0 = background
  ImageU16 depth;    // 0xFFFF = background
  ImageU16 rgb555;   // X1R5G5B5 (0 where not drawn); with kOutRgb555 or the material path
  ImageRgba8 rgba;   // straight alpha, transparent background; with kOutRgba
  ClipCounts clip;   // voxels plotted and of them clipped by the canvas edge
};

// Pixel bounding box relative to the anchor (inclusive); empty when nothing is drawn.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x1 < x0 || y1 < y0; }
  void add(int x, int y);
  void add(const PixelBox& b);
};

// The footprint box of every voxel the prepared view plots, before clipping,
// each side clamped to kMaxExtent pixels from the anchor.
inline constexpr int kMaxExtent = 4096;
PixelBox view_extent(const PreparedView& view);
// The part of view_extent one object adds: the footprints of voxels whose
// 24.8 positions (as the walk gives them) span [x0, x1] × [y0, y1], clamped
// as above. extent_bound (extent_bound.h) takes its bound through it too.
PixelBox footprint_box(const PreparedView& view, const PreparedObject& object, int64_t x0, int64_t y0,
                       int64_t x1, int64_t y1);

// The union of view_extent over the given facings and frames (spec's other
// options held), the function sheets use to size their cells.
PixelBox scene_extent(const Scene& scene, const ViewSpec& spec, std::span<const int> facings,
                      std::span<const int> frames, PreparedView& scratch);

// The largest image side accepted by default (`--max-size`): the common GPU
// texture limit. Far-apart objects make extents and canvases of any size; a
// canvas or sheet over the limit is an error before anything is allocated.
inline constexpr int kDefaultMaxSize = 16384;
// An Error naming WHAT, its size and `--max-size` when a side of W×H is above MAX_SIZE.
core::Status check_image_size(const char* what, int64_t w, int64_t h, int max_size);

// Frames 0..F−1 of the scene, F the largest frame count of the parts that
// follow the spec's frame (at least 1), at FRAME_COUNTER's full uint32 width.
int64_t scene_frames(const Scene& scene);

// The destination of a view: spec.canvas if set; else the game cell of the
// zoom, grown with spec.fit to the extent over all 8 facings and all frames
// (plus one column and row so the edge rule clips nothing).
Canvas resolve_canvas(const Scene& scene, const ViewSpec& spec, PreparedView& scratch);
// resolve_canvas, or check_image_size's Error when it is over MAX_SIZE a
// side; no pixel is allocated either way (render_view with the result as
// spec.canvas then draws exactly what it would have drawn).
core::Result<Canvas> resolve_canvas_within(const Scene& scene, const ViewSpec& spec, int max_size,
                                           PreparedView& scratch);
Canvas fit_canvas(const Canvas& cell, const PixelBox& extent);
// The smallest canvas that holds every pixel of BOX (anchor-relative) plus one
// column and row, so that the edge rule clips nothing; 1×1 for an empty box.
Canvas tight_canvas(const PixelBox& box);

void render_view(const Scene& scene, const ViewSpec& spec, PreparedView& scratch, Frame& out,
                 unsigned outputs = kOutAll);
Frame render_view(const Scene& scene, const ViewSpec& spec, unsigned outputs = kOutAll);

// Draws an already prepared view into OUT (sized to view.canvas) and resolves.
// KERNEL = scalar forces the reference kernel (tests compare the two).
enum class Kernel { best, scalar };
void draw_prepared(const PreparedView& view, const PaletteRgb& palette, Frame& out,
                   unsigned outputs = kOutAll, Kernel kernel = Kernel::best);

// draw_prepared in its three steps, for a frame composed of several draws
// (sheets draw the objects that stay still once, render/sheet.cpp):
// clear_frame sizes OUT to CANVAS and clears index, depth and, with RGB555,
// rgb555; splat_into draws VIEW (on OUT's canvas) without clearing;
// resolve_frame derives coverage and the asked outputs from depth, index and
// (MATERIAL: the kernel wrote it) rgb555.
void clear_frame(const Canvas& canvas, bool rgb555, Frame& out);
void splat_into(const PreparedView& view, Frame& out, Kernel kernel = Kernel::best);
void resolve_frame(const PaletteRgb& palette, bool material, Frame& out, unsigned outputs);

}  // namespace cvrsplat::render
