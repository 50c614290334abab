// cvrsplat::io — comparing two RGBA images (`cvrsplat diff`, golden tests).
//
// compare_images looks at every pixel of two same-sized images once and
// reports, in 0..255 channel units: how many pixels differ at all, how many
// differ by more than a per-channel threshold ("failing"), the largest
// channel difference with where it is and both pixel values, the first
// differing pixel in row-major order with both values, mean and RMS error
// over all channels, and PSNR. Two pixels that are both fully transparent
// (alpha 0) are equal whatever their colour channels say: what is under
// alpha 0 is never seen, and indexed writers may leave different colours
// there. Images of different sizes are not compared pixel by pixel; the
// stats then carry only both sizes, and passes() is false.
#pragma once

#include <cstdint>

#include "render/image.h"

namespace cvrsplat::io {

struct PixelPair {
  int x = -1, y = -1;  // -1: none
  render::Rgba8 a{}, b{};
};

struct DiffStats {
  int width_a = 0, height_a = 0, width_b = 0, height_b = 0;
  int threshold = 0;         // per-channel tolerance used for `failing`
  uint64_t pixels = 0;       // pixels compared (0 when the sizes differ)
  uint64_t differing = 0;    // pixels with any channel different
  uint64_t failing = 0;      // pixels with a channel difference > threshold
  int max_error = 0;         // largest channel difference
  int max_channel = -1;      // 0..3 = R, G, B, A of max_at; -1 when identical
  PixelPair max_at;          // first pixel (row-major) holding max_error
  PixelPair first;           // first differing pixel (row-major)
  double mean_error = 0;     // mean |a - b| per channel
  double rms_error = 0;
  double psnr = 0;           // dB, peak 255; +infinity when identical

  bool same_size() const { return width_a == width_b && height_a == height_b; }
  double percent(uint64_t n) const { return pixels ? 100.0 * double(n) / double(pixels) : 0.0; }
};

DiffStats compare_images(const render::ImageRgba8& a, const render::ImageRgba8& b, int threshold = 0);

// The verdict: fails when the sizes differ, or when the failing pixels are
// more than allowed_count AND more than allowed_percent of all pixels (each
// allowance alone lets that many through; both 0 means no pixel may fail).
bool passes(const DiffStats& s, uint64_t allowed_count = 0, double allowed_percent = 0.0);

// A picture of where two same-sized images differ: failing pixels red
// (255,0,0), pixels that differ within the threshold orange (255,160,0),
// equal pixels a dark grey copy of A (a quarter of its luminance over
// black) for context; opaque. Returns an empty image when the sizes differ.
render::ImageRgba8 make_diff_image(const render::ImageRgba8& a, const render::ImageRgba8& b, int threshold = 0);

}  // namespace cvrsplat::io
