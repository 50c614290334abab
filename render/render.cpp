#include "render/render.h"
#include "render/stage_stats.h"

#include <algorithm>

#include "render/detail/splat_plot.h"

namespace cvrsplat::render {

void PixelBox::add(int x, int y) {
  if (empty()) { x0 = x1 = x; y0 = y1 = y; return; }
  x0 = std::min(x0, x); x1 = std::max(x1, x);
  y0 = std::min(y0, y); y1 = std::max(y1, y);
}

void PixelBox::add(const PixelBox& b) {
  if (b.empty()) return;
  add(b.x0, b.y0);
  add(b.x1, b.y1);
}

PixelBox footprint_box(const PreparedView& view, const PreparedObject& o, int64_t x0, int64_t y0,
                       int64_t x1, int64_t y1) {
  // Clamped to kMaxExtent px around the anchor, in 64 bits, so that absurd
  // scales from untrusted files cannot overflow or ask for a canvas that
  // cannot be allocated.
  auto pix = [](int64_t v, int anchor) {
    return int(std::clamp<int64_t>((v >> 8) - anchor, -kMaxExtent, kMaxExtent));
  };
  const int ax = view.canvas.ax, ay = view.canvas.ay;
  const detail::Foot foot = detail::foot_of(view, o);
  const int64_t hx = foot == detail::Foot::cover ? detail::cover_half_fixed(o.cover_half_x) : 0;
  const int64_t hy = foot == detail::Foot::cover ? detail::cover_half_fixed(o.cover_half_y) : 0;
  PixelBox box;
  box.add(pix(x0 - hx, ax), pix(y0 - hy, ay));
  box.add(pix(x1 + hx, ax), pix(y1 + hy, ay));
  if (foot == detail::Foot::block) { ++box.x1; ++box.y1; }
  return box;
}

PixelBox view_extent(const PreparedView& view) {
  // The clamp and the footprint offsets are monotonic in X and Y, so the box
  // of the footprints is that of the objects' position extremes (splat.h,
  // object_bounds): one pass without lookups.
  PixelBox box;
  for (const PreparedObject& o : view.objects) {
    const PositionBounds pb = object_bounds(view, o);
    if (pb.voxels == 0) continue;
    box.add(footprint_box(view, o, pb.x0, pb.y0, pb.x1, pb.y1));
  }
  return box;
}

int64_t scene_frames(const Scene& scene) {
  int64_t f = 1;
  for (const ScenePart& p : scene.parts) {
    if (!p.model || p.frame >= 0) continue;
    const core::Model& a = p.anim ? *p.anim : *p.model;
    f = std::max<int64_t>(f, a.frames);  // FRAME_COUNTER at its full uint32 width
  }
  return f;
}

PixelBox scene_extent(const Scene& scene, const ViewSpec& spec, std::span<const int> facings,
                      std::span<const int> frames, PreparedView& scratch) {
  PixelBox box;
  ViewSpec s = spec;
  const Canvas cell = game_cell(spec.zoom);
  for (int facing : facings)
    for (int frame : frames) {
      s.facing = facing;
      s.frame = frame;
      prepare_view(scene, s, cell, scratch);
      box.add(view_extent(scratch));
    }
  return box;
}

Canvas tight_canvas(const PixelBox& b) {
  if (b.empty()) return Canvas{1, 1, 0, 0};
  return Canvas{b.x1 - b.x0 + 2, b.y1 - b.y0 + 2, -b.x0, -b.y0};
}

Canvas fit_canvas(const Canvas& cell, const PixelBox& e) {
  if (e.empty()) return cell;
  // The cell in anchor coordinates, grown to the extent; +1 right and bottom
  // so that the edge rule (splat_plot.h) never clips.
  const int x0 = std::min(-cell.ax, e.x0), y0 = std::min(-cell.ay, e.y0);
  const int x1 = std::max(cell.width - 1 - cell.ax, e.x1 + 1);
  const int y1 = std::max(cell.height - 1 - cell.ay, e.y1 + 1);
  return Canvas{x1 - x0 + 1, y1 - y0 + 1, -x0, -y0};
}

namespace {

// Frames 0..D−1 of the extent pass reach every pose. A part's pose at frame
// f is its tracks' entry f mod F (F its frame count; prepare.cpp), and at or
// past the end of its tracks (length T) the untransformed pose: frames
// 0..min(F, T+1)−1 show each of its poses. A view's extent is the union of
// its objects' boxes, each set by its own part's pose alone, so the union
// over all frames is the union over frames 0..D−1, D the largest of those
// counts: a FRAME_COUNTER of 67 M or 4 G (a fuzz finding) with short tracks
// no longer means that many passes, whichever parts wrap.
int64_t distinct_frames(const Scene& scene) {
  const int64_t n = scene_frames(scene);
  int64_t d = 1;
  for (const ScenePart& p : scene.parts) {
    if (!p.model || p.frame >= 0) continue;
    size_t t = 0;
    for (const core::Model* m : {p.model, p.anim})
      if (m)
        for (const core::Object& o : m->objects)
          t = std::max({t, o.anim.flags.size(), o.anim.location.size(), o.anim.matrix.size()});
    const core::Model& a = p.anim ? *p.anim : *p.model;
    d = std::max(d, std::min<int64_t>(a.frames, int64_t(t) + 1));
  }
  return std::min(n, d);
}

}  // namespace

core::Status check_image_size(const char* what, int64_t w, int64_t h, int max_size) {
  if (w <= max_size && h <= max_size) return core::Ok{};
  return core::make_error(core::ErrorKind::limit, std::string(what) + " would be " + std::to_string(w) + "x" +
                                                      std::to_string(h) + " px, over the limit of " +
                                                      std::to_string(max_size) +
                                                      " px a side (--max-size raises it)");
}

Canvas resolve_canvas(const Scene& scene, const ViewSpec& spec, PreparedView& scratch) {
  if (spec.canvas) return *spec.canvas;
  const Canvas cell = game_cell(spec.zoom);
  if (!spec.fit) return cell;
  const int facings[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const int n = int(distinct_frames(scene));  // at most a track's length + 1, which fits
  PixelBox box;
  for (int f = 0; f < n; ++f) box.add(scene_extent(scene, spec, facings, std::span(&f, 1), scratch));
  return fit_canvas(cell, box);
}

core::Result<Canvas> resolve_canvas_within(const Scene& scene, const ViewSpec& spec, int max_size,
                                           PreparedView& scratch) {
  const Canvas c = resolve_canvas(scene, spec, scratch);
  CVRSPLAT_RETURN_IF_ERROR(check_image_size("the canvas", c.width, c.height, max_size));
  return c;
}

namespace {

uint16_t to555(const std::array<uint8_t, 3>& c) {
  return uint16_t(((c[0] >> 3) << 10) | ((c[1] >> 3) << 5) | (c[2] >> 3));
}

uint8_t widen5(unsigned v) { return uint8_t((v << 3) | (v >> 2)); }

}  // namespace

void clear_frame(const Canvas& c, bool rgb555, Frame& out) {
  out.canvas = c;
  out.clip = {};
  out.index.resize(c.width, c.height);
  out.index.fill(0);
  out.depth.resize(c.width, c.height);
  out.depth.fill(0xFFFF);  // engine-render §2: the z-buffer is cleared to 0xFFFF
  if (rgb555) {
    out.rgb555.resize(c.width, c.height);
    out.rgb555.fill(0);
  }
}

void splat_into(const PreparedView& view, Frame& out, Kernel kernel) {
  const Canvas& c = out.canvas;
  if (c.width <= 0 || c.height <= 0) return;
  SplatTarget t;
  t.index = out.index.data();
  t.index_stride = out.index.stride();
  t.depth = out.depth.data();
  t.depth_stride = out.depth.stride();
  if (view.want_rgb555) {
    t.rgb555 = out.rgb555.data();
    t.rgb555_stride = out.rgb555.stride();
  }
  t.width = c.width;
  t.height = c.height;
  const StageTimer splat(Stage::splat);
  ClipCounts clip;
  if (kernel == Kernel::scalar)
    splat_view_scalar(view, t, clip);
  else
    splat_view(view, t, clip);
  out.clip.voxels += clip.voxels;
  out.clip.clipped += clip.clipped;
  count_voxels(clip.voxels);
}

void resolve_frame(const PaletteRgb& palette, bool material, Frame& out, unsigned outputs) {
  const Canvas& c = out.canvas;
  const bool rgb = material || (outputs & kOutRgb555);
  // A written depth is always below 0xFFFF (strict test), so depth is the coverage.
  out.coverage.resize(c.width, c.height);
  if (outputs & kOutRgba) out.rgba.resize(c.width, c.height);
  for (int y = 0; y < c.height; ++y) {
    const uint16_t* d = out.depth.row(y);
    const uint8_t* ix = out.index.row(y);
    uint8_t* cv = out.coverage.row(y);
    uint16_t* r5 = rgb ? out.rgb555.row(y) : nullptr;
    Rgba8* px = (outputs & kOutRgba) ? out.rgba.row(y) : nullptr;
    for (int x = 0; x < c.width; ++x) {
      const bool on = d[x] != 0xFFFF;
      cv[x] = on;
      if (r5 && !material) r5[x] = on ? to555(palette[ix[x]]) : 0;
      if (!px) continue;
      if (!on) {
        px[x] = Rgba8{};
      } else if (material) {
        const unsigned v = r5[x];
        px[x] = Rgba8{widen5((v >> 10) & 31), widen5((v >> 5) & 31), widen5(v & 31), 255};
      } else {
        const auto& p = palette[ix[x]];
        px[x] = Rgba8{p[0], p[1], p[2], 255};
      }
    }
  }
}

void draw_prepared(const PreparedView& view, const PaletteRgb& palette, Frame& out,
                   unsigned outputs, Kernel kernel) {
  const StageTimer resolve(Stage::resolve);  // the clears and the colour pass; the kernel is timed apart
  clear_frame(view.canvas, view.want_rgb555 || (outputs & kOutRgb555), out);
  splat_into(view, out, kernel);
  resolve_frame(palette, view.want_rgb555, out, outputs);
}

void render_view(const Scene& scene, const ViewSpec& spec, PreparedView& scratch, Frame& out,
                 unsigned outputs) {
  const Canvas canvas = resolve_canvas(scene, spec, scratch);
  prepare_view(scene, spec, canvas, scratch);
  draw_prepared(scratch, scene.rgb(), out, outputs);
}

Frame render_view(const Scene& scene, const ViewSpec& spec, unsigned outputs) {
  PreparedView scratch;
  Frame out;
  render_view(scene, spec, scratch, out, outputs);
  return out;
}

}  // namespace cvrsplat::render
