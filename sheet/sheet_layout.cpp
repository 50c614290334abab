// Sheet layouts: the grid of equal cells, and trimmed cells packed by
// stb_rect_pack (Debian's libstb-dev), never rotated.
#include <algorithm>
#include <cmath>

#include "sheet/sheet.h"

#define STB_RECT_PACK_IMPLEMENTATION
#define STBRP_STATIC
#include <stb/stb_rect_pack.h>

namespace cvrsplat::sheet {
namespace {

void grid(int pad, const render::Canvas& cell, Sheet& sheet) {
  const int cols = int(sheet.frames.size()), rows = int(sheet.facings.size());
  sheet.width = pad + cols * (cell.width + pad);
  sheet.height = pad + rows * (cell.height + pad);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      SheetCell& sc = sheet.cells[size_t(r * cols + c)];
      sc.x = pad + c * (cell.width + pad);
      sc.y = pad + r * (cell.height + pad);
      sc.w = cell.width;
      sc.h = cell.height;
    }
}

// Packs the cells' (w+pad)×(h+pad) rectangles into a strip WIDTH wide;
// returns the height used, or −1 when they do not fit.
int pack(int width, int pad, std::vector<stbrp_rect>& rects) {
  int height = pad;
  for (const auto& r : rects) height += r.h;
  std::vector<stbrp_node> nodes(size_t(std::max(width, 1)));
  stbrp_context ctx;
  stbrp_init_target(&ctx, width, height, nodes.data(), int(nodes.size()));
  if (!stbrp_pack_rects(&ctx, rects.data(), int(rects.size()))) return -1;
  int used = 0;
  for (const auto& r : rects) used = std::max(used, r.y + r.h);
  return used;
}

void packed(int pad, Sheet& sheet) {
  std::vector<stbrp_rect> rects(sheet.cells.size());
  long long area = 0;
  int widest = 1;
  for (size_t i = 0; i < rects.size(); ++i) {
    rects[i].id = int(i);
    rects[i].w = sheet.cells[i].w + pad;
    rects[i].h = sheet.cells[i].h + pad;
    area += (long long)rects[i].w * rects[i].h;
    widest = std::max(widest, rects[i].w);
  }
  // A few strip widths around the square root of the area; the smallest
  // sheet wins (ties: the narrower). Deterministic for the same cells.
  const int side = int(std::ceil(std::sqrt(double(area))));
  int best_w = 0, best_h = 0;
  std::vector<stbrp_rect> best;
  for (double f : {1.0, 1.1, 1.25, 1.5, 2.0}) {
    const int w = std::max(widest, int(std::ceil(side * f)));
    std::vector<stbrp_rect> r = rects;
    const int h = pack(w, pad, r);
    if (h < 0) continue;
    if (best.empty() || (long long)w * h < (long long)best_w * best_h) {
      best_w = w;
      best_h = h;
      best = std::move(r);
    }
  }
  sheet.width = pad + best_w;
  sheet.height = pad + best_h;
  for (const auto& r : best) {
    SheetCell& c = sheet.cells[size_t(r.id)];
    c.x = pad + r.x;
    c.y = pad + r.y;
  }
}

}  // namespace

void layout_sheet(SheetLayout layout, int padding, const render::Canvas& cell,
                  const std::vector<render::PixelBox>& trims, Sheet& sheet) {
  const int pad = std::max(padding, 0);
  const size_t cols = sheet.frames.size();
  sheet.cells.assign(trims.size(), SheetCell{});
  for (size_t i = 0; i < trims.size(); ++i) {
    SheetCell& c = sheet.cells[i];
    c.facing = sheet.facings[i / cols];
    c.frame = sheet.frames[i % cols];
    if (layout != SheetLayout::packed) continue;
    const render::PixelBox& b = trims[i];
    c.trimmed = true;
    if (b.empty()) {  // nothing drawn: one transparent pixel at the anchor
      c.trim_x = std::clamp(cell.ax, 0, cell.width - 1);
      c.trim_y = std::clamp(cell.ay, 0, cell.height - 1);
      c.w = c.h = 1;
    } else {
      c.trim_x = b.x0;
      c.trim_y = b.y0;
      c.w = b.x1 - b.x0 + 1;
      c.h = b.y1 - b.y0 + 1;
    }
  }
  if (layout == SheetLayout::packed && !sheet.cells.empty())
    packed(pad, sheet);
  else
    grid(pad, cell, sheet);
}

}  // namespace cvrsplat::sheet
