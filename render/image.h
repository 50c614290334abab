// cvrsplat::render — pixel buffers.
//
// Image<T> owns a width × height grid of T stored row by row with an explicit
// stride (in elements, stride >= width); row(y) points at the first element of
// row y and at(x, y) = row(y)[x]. Elements between width and stride are
// padding: they exist, but no function here reads or promises their values.
// resize() reuses the buffer whenever it is large enough (it never shrinks
// it), so a frame buffer resized per view allocates only when it grows; the
// contents after resize() are unspecified — call fill(). No bounds checks:
// callers pass 0 <= x < width, 0 <= y < height; sizes are never negative.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cvrsplat::render {

// One RGBA pixel, 8 bits per channel, straight (unpremultiplied) alpha, in
// memory order r, g, b, a — so an Image<Rgba8> row is a plain RGBA8 scanline.
struct Rgba8 {
  uint8_t r = 0, g = 0, b = 0, a = 0;
  bool operator==(const Rgba8&) const = default;
};
static_assert(sizeof(Rgba8) == 4, "Rgba8 must be 4 packed bytes");

template <class T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, const T& value = T{}) {
    resize(width, height);  // a new buffer is value-initialised: T{} needs no second pass
    if (!(value == T{})) fill(value);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int stride() const { return stride_; }  // elements from row(y) to row(y + 1)
  bool empty() const { return width_ == 0 || height_ == 0; }
  size_t capacity() const { return data_.size(); }  // elements owned

  T* row(int y) { return data_.data() + static_cast<size_t>(y) * stride_; }
  const T* row(int y) const { return data_.data() + static_cast<size_t>(y) * stride_; }
  T& at(int x, int y) { return row(y)[x]; }
  const T& at(int x, int y) const { return row(y)[x]; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }

  // stride 0 means stride = width. Negative sizes are taken as 0 and a
  // stride below width as width.
  void resize(int width, int height, int stride = 0) {
    width_ = std::max(width, 0);
    height_ = std::max(height, 0);
    stride_ = std::max(stride, width_);
    const size_t need = static_cast<size_t>(stride_) * height_;
    if (need > data_.size()) data_.resize(need);
  }

  // Sets every element of every row, padding included.
  void fill(const T& value) {
    std::fill(data_.begin(), data_.begin() + static_cast<ptrdiff_t>(stride_) * height_, value);
  }

  // Same size and the same pixels; stride and padding are ignored.
  bool operator==(const Image& o) const {
    if (width_ != o.width_ || height_ != o.height_) return false;
    for (int y = 0; y < height_; ++y)
      if (!std::equal(row(y), row(y) + width_, o.row(y))) return false;
    return true;
  }

 private:
  int width_ = 0, height_ = 0, stride_ = 0;
  std::vector<T> data_;
};

// Whether any pixel (padding excluded) satisfies PRED: "was anything drawn?"
template <class T, class Pred>
bool any_pixel(const Image<T>& img, Pred pred) {
  for (int y = 0; y < img.height(); ++y)
    if (std::any_of(img.row(y), img.row(y) + img.width(), pred)) return true;
  return false;
}

using ImageU8 = Image<uint8_t>;     // palette indices, coverage masks (0 = not drawn)
using ImageU16 = Image<uint16_t>;   // depth, X1R5G5B5 colour
using ImageRgba8 = Image<Rgba8>;

}  // namespace cvrsplat::render
