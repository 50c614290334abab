#include "io/image_diff.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace cvrsplat::io {
namespace {

// Channel differences of one pixel pair; returns the largest. Both fully
// transparent: equal (image_diff.h).
int channel_diffs(const render::Rgba8& p, const render::Rgba8& q, int d[4]) {
  if (p.a == 0 && q.a == 0) {
    d[0] = d[1] = d[2] = d[3] = 0;
    return 0;
  }
  d[0] = std::abs(p.r - q.r);
  d[1] = std::abs(p.g - q.g);
  d[2] = std::abs(p.b - q.b);
  d[3] = std::abs(p.a - q.a);
  int m = 0;
  for (int c = 0; c < 4; ++c)
    if (d[c] > m) m = d[c];
  return m;
}

}  // namespace

DiffStats compare_images(const render::ImageRgba8& a, const render::ImageRgba8& b, int threshold) {
  DiffStats s;
  s.width_a = a.width();
  s.height_a = a.height();
  s.width_b = b.width();
  s.height_b = b.height();
  s.threshold = threshold;
  if (!s.same_size()) return s;
  s.pixels = uint64_t(a.width()) * uint64_t(a.height());
  uint64_t sum = 0, sum_sq = 0;
  for (int y = 0; y < a.height(); ++y) {
    const render::Rgba8* pa = a.row(y);
    const render::Rgba8* pb = b.row(y);
    // Equal rows are the common case in golden tests; skip them in one compare.
    if (std::memcmp(pa, pb, sizeof(render::Rgba8) * size_t(a.width())) == 0) continue;
    for (int x = 0; x < a.width(); ++x) {
      int d[4];
      const int m = channel_diffs(pa[x], pb[x], d);
      if (m == 0) continue;
      if (s.differing++ == 0) s.first = {x, y, pa[x], pb[x]};
      if (m > threshold) ++s.failing;
      for (int c = 0; c < 4; ++c) {
        sum += uint64_t(d[c]);
        sum_sq += uint64_t(d[c] * d[c]);
        if (d[c] > s.max_error) {
          s.max_error = d[c];
          s.max_channel = c;
          s.max_at = {x, y, pa[x], pb[x]};
        }
      }
    }
  }
  const double values = 4.0 * double(s.pixels);
  if (values > 0) {
    s.mean_error = double(sum) / values;
    const double mse = double(sum_sq) / values;
    s.rms_error = std::sqrt(mse);
    s.psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  } else {
    s.psnr = std::numeric_limits<double>::infinity();
  }
  return s;
}

bool passes(const DiffStats& s, uint64_t allowed_count, double allowed_percent) {
  if (!s.same_size()) return false;
  return s.failing <= allowed_count || s.percent(s.failing) <= allowed_percent;
}

render::ImageRgba8 make_diff_image(const render::ImageRgba8& a, const render::ImageRgba8& b, int threshold) {
  render::ImageRgba8 out;
  if (a.width() != b.width() || a.height() != b.height()) return out;
  out.resize(a.width(), a.height());
  for (int y = 0; y < a.height(); ++y) {
    const render::Rgba8* pa = a.row(y);
    const render::Rgba8* pb = b.row(y);
    render::Rgba8* o = out.row(y);
    for (int x = 0; x < a.width(); ++x) {
      int d[4];
      const int m = channel_diffs(pa[x], pb[x], d);
      if (m > threshold) {
        o[x] = {255, 0, 0, 255};
      } else if (m > 0) {
        o[x] = {255, 160, 0, 255};
      } else {
        // Rec. 601 luma in integers, times alpha, quartered: context, never mistaken for a mark.
        const int luma = (299 * pa[x].r + 587 * pa[x].g + 114 * pa[x].b) / 1000;
        const auto g = uint8_t(luma * pa[x].a / 255 / 4);
        o[x] = {g, g, g, 255};
      }
    }
  }
  return out;
}

}  // namespace cvrsplat::io
