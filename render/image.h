// cvrsplat::render — pixel buffers.
//
// Image<T> owns a width × height grid of T stored row by row with an explicit
// stride (in elements, stride >= width); row(y) points at the first element of
// row y and at(x, y) = row(y)[x]. Elements between width and stride are
// padding: they exist, but no function here reads or promises their values.
// resize() reuses the buffer whenever it is large enough (it never shrinks
// it), so a frame buffer resized per view allocates only when it grows; the
// contents after resize() are unspecified — call fill(). A new buffer is
// zero (value-initialised) and comes from calloc, which does not write
// memory the system already gave zeroed (a fresh mapping): a new sheet's
// megabytes then cost the kernel's zeroing of each page once, not a second
// fill pass too. No bounds checks:
// callers pass 0 <= x < width, 0 <= y < height; sizes are never negative.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

namespace cvrsplat::render {

// One RGBA pixel, 8 bits per channel, straight (unpremultiplied) alpha, in
// memory order r, g, b, a — so an Image<Rgba8> row is a plain RGBA8 scanline.
struct Rgba8 {
  uint8_t r = 0, g = 0, b = 0, a = 0;
  bool operator==(const Rgba8&) const = default;
};
static_assert(sizeof(Rgba8) == 4, "Rgba8 must be 4 packed bytes");

// Bytes every Image has allocated so far (never decreases): the buffers come
// from calloc/malloc, not operator new, and the tests that bound a job's
// memory by its allocations (tests/alloc_counter.h) add this.
inline std::atomic<uint64_t> g_image_bytes{0};
inline uint64_t image_bytes_allocated() { return g_image_bytes.load(std::memory_order_relaxed); }

template <class T>
class Image {
  // Zero bytes are T{} and copies are bytes (the pixel types below).
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  Image() = default;
  Image(int width, int height, const T& value = T{}) {
    resize(width, height);  // a new buffer is zero, which is T{}: no second pass
    if (!(value == T{})) fill(value);
  }
  Image(const Image& o) : width_(o.width_), height_(o.height_), stride_(o.stride_) { assign(o); }
  Image& operator=(const Image& o) {
    if (this != &o) {
      width_ = o.width_, height_ = o.height_, stride_ = o.stride_;
      assign(o);
    }
    return *this;
  }
  Image(Image&& o) noexcept { swap(o); }
  Image& operator=(Image&& o) noexcept {
    Image(std::move(o)).swap(*this);
    return *this;
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int stride() const { return stride_; }  // elements from row(y) to row(y + 1)
  bool empty() const { return width_ == 0 || height_ == 0; }
  size_t capacity() const { return size_; }  // elements owned

  T* row(int y) { return data() + static_cast<size_t>(y) * stride_; }
  const T* row(int y) const { return data() + static_cast<size_t>(y) * stride_; }
  T& at(int x, int y) { return row(y)[x]; }
  const T& at(int x, int y) const { return row(y)[x]; }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }

  // stride 0 means stride = width. Negative sizes are taken as 0 and a
  // stride below width as width.
  void resize(int width, int height, int stride = 0) {
    width_ = std::max(width, 0);
    height_ = std::max(height, 0);
    stride_ = std::max(stride, width_);
    const size_t need = static_cast<size_t>(stride_) * height_;
    if (need <= size_) return;
    if (need <= allocated_) {  // after a copy from a smaller image: what is new is zero
      std::memset(static_cast<void*>(data() + size_), 0, (need - size_) * sizeof(T));
    } else {  // grown like a vector: the old elements kept, the new ones zero
      Buffer grown(allocate(need, true));
      if (size_) std::memcpy(static_cast<void*>(grown.get()), data(), size_ * sizeof(T));
      data_ = std::move(grown);
      allocated_ = need;
    }
    size_ = need;
  }

  // Sets every element of every row, padding included.
  void fill(const T& value) { std::fill(data(), data() + static_cast<ptrdiff_t>(stride_) * height_, value); }

  // Same size and the same pixels; stride and padding are ignored.
  bool operator==(const Image& o) const {
    if (width_ != o.width_ || height_ != o.height_) return false;
    for (int y = 0; y < height_; ++y)
      if (!std::equal(row(y), row(y) + width_, o.row(y))) return false;
    return true;
  }

  void swap(Image& o) noexcept {
    std::swap(width_, o.width_), std::swap(height_, o.height_), std::swap(stride_, o.stride_);
    std::swap(size_, o.size_), std::swap(allocated_, o.allocated_);
    data_.swap(o.data_);
  }

 private:
  struct Free {
    void operator()(T* p) const noexcept { std::free(p); }
  };
  using Buffer = std::unique_ptr<T, Free>;
  // N elements, zero (calloc) or unwritten (malloc) for a caller that writes them all.
  static T* allocate(size_t n, bool zero) {
    void* p = zero ? std::calloc(n, sizeof(T)) : std::malloc(n * sizeof(T));
    if (!p) throw std::bad_alloc();  // as std::vector did
    g_image_bytes.fetch_add(n * sizeof(T), std::memory_order_relaxed);
    return static_cast<T*>(p);
  }
  // O's elements (all it owns), into this buffer when it is large enough.
  void assign(const Image& o) {
    if (o.size_ > allocated_) {
      data_.reset(allocate(o.size_, false));  // every byte is copied below
      allocated_ = o.size_;
    }
    size_ = o.size_;
    if (size_) std::memcpy(static_cast<void*>(data()), o.data(), size_ * sizeof(T));
  }

  int width_ = 0, height_ = 0, stride_ = 0;
  size_t size_ = 0, allocated_ = 0;  // elements owned (all zero when new), and allocated
  Buffer data_;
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
