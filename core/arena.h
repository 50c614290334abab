// cvrsplat::core — storage of the decoded model's arrays.
//
// PodArray<T> is a vector of trivially copyable T whose elements live either
// in its own heap buffer or in an Arena it does not own. The decoder carves
// every voxel array, chain list and animation track of a Model out of the
// Model's Arena (one bump allocation per array instead of a malloc each:
// ~10 per object, the cost that kept files of many small objects slow);
// code that builds models (import, tests, cvr_write) uses PodArray like a
// std::vector and its arrays own their storage.
//
// Contract:
// - Growing a borrowed array (push_back, reserve, resize past its capacity)
//   copies it into a heap buffer of its own; writing its elements in place
//   writes the arena.
// - A copy-constructed PodArray owns its storage, so a copied Object or
//   Model is independent of the one it was copied from (copy-assignment
//   reuses the target's storage when it is large enough, as std::vector).
// - Moving transfers the storage as it is: an array moved out of a decoded
//   Model still views that Model's arena and must not outlive the Model
//   (copy it instead). Moving the Model itself keeps every view valid (the
//   arena's blocks never move).
// - resize(n) leaves new elements default-initialised (unwritten), like the
//   allocator it replaces: the decoder sizes arrays to a bound and writes
//   every element it keeps (a zero fill cost a quarter of the decode time).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace cvrsplat::core {

template <class T>
class PodArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;
  using size_type = size_t;

  PodArray() = default;
  PodArray(std::initializer_list<T> values) { assign(values.begin(), values.end()); }
  PodArray(const PodArray& other) { assign(other.begin(), other.end()); }
  PodArray(PodArray&& other) noexcept
      : data_(other.data_), size_(other.size_), cap_(other.cap_), owned_(other.owned_) {
    other.forget();
  }
  PodArray& operator=(const PodArray& other) {
    if (this != &other) assign(other.begin(), other.end());
    return *this;
  }
  PodArray& operator=(PodArray&& other) noexcept {
    if (this != &other) {
      release();
      data_ = other.data_, size_ = other.size_, cap_ = other.cap_, owned_ = other.owned_;
      other.forget();
    }
    return *this;
  }
  PodArray& operator=(std::initializer_list<T> values) {
    assign(values.begin(), values.end());
    return *this;
  }
  ~PodArray() { release(); }

  // An empty array whose first `capacity` elements are borrowed from memory
  // that outlives it (an Arena block, suitably aligned for T).
  static PodArray borrowed(T* storage, size_t capacity) {
    PodArray a;
    a.data_ = storage;
    a.cap_ = capacity;
    return a;
  }
  bool borrowed() const { return data_ && !owned_; }

  size_t size() const { return size_; }
  size_t capacity() const { return cap_; }
  bool empty() const { return size_ == 0; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  // Checked like std::vector::at (throws std::out_of_range).
  const T& at(size_t i) const {
    if (i >= size_) throw std::out_of_range("PodArray::at");
    return data_[i];
  }
  T& front() { return data_[0]; }
  const T& front() const { return data_[0]; }
  T& back() { return data_[size_ - 1]; }
  const T& back() const { return data_[size_ - 1]; }

  void reserve(size_t n) {
    if (n > cap_) reallocate(n);
  }
  void resize(size_t n) {
    if (n > cap_) reallocate(std::max(n, 2 * cap_));
    size_ = n;
  }
  void resize(size_t n, const T& value) {
    const T v = value;  // may alias an element
    const size_t old = size_;
    resize(n);
    if (n > old) std::fill(data_ + old, data_ + n, v);
  }
  void push_back(const T& value) {
    if (size_ == cap_) {
      const T v = value;  // may alias an element
      reallocate(std::max<size_t>(8, 2 * cap_));
      data_[size_++] = v;
      return;
    }
    data_[size_++] = value;
  }
  void pop_back() { --size_; }
  void clear() { size_ = 0; }
  void assign(size_t n, const T& value) {
    const T v = value;
    clear();
    resize(n, v);
  }
  template <std::input_iterator It>
  void assign(It first, It last) {
    const size_t n = size_t(std::distance(first, last));
    if (n > cap_) {
      release();
      reallocate(n);
    }
    std::copy(first, last, data_);
    size_ = n;
  }

  friend bool operator==(const PodArray& a, const PodArray& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }

 private:
  void reallocate(size_t n) {
    T* fresh = std::allocator<T>().allocate(n);
    const size_t keep = size_;
    if (keep) std::memcpy(static_cast<void*>(fresh), data_, keep * sizeof(T));
    release();
    data_ = fresh, size_ = keep, cap_ = n, owned_ = true;
  }
  void release() {
    if (owned_) std::allocator<T>().deallocate(data_, cap_);
    forget();
  }
  void forget() { data_ = nullptr, size_ = 0, cap_ = 0, owned_ = false; }

  T* data_ = nullptr;
  size_t size_ = 0;
  size_t cap_ = 0;
  bool owned_ = false;
};

// Bump allocator for a Model's arrays: blocks are never moved or freed until
// the Arena is, so pointers into them stay valid when the Arena (or the
// Model holding it) is moved. Copying gives an empty Arena, because copied
// PodArrays own their storage. Nothing is constructed or zeroed. The blocks
// form a list through a header at the start of each, so a Model whose
// arrays fit one block costs one allocation.
class Arena {
 public:
  Arena() = default;
  Arena(const Arena&) {}
  Arena& operator=(const Arena&) { return *this; }  // the arrays assigned beside it keep their storage
  Arena(Arena&& other) noexcept { *this = std::move(other); }
  Arena& operator=(Arena&& other) noexcept {
    if (this != &other) {
      release();
      top_ = std::exchange(other.top_, nullptr);
      used_ = std::exchange(other.used_, 0);
      spent_ = std::exchange(other.spent_, 0);
      next_block_ = std::exchange(other.next_block_, 0);
    }
    return *this;
  }
  ~Arena() { release(); }

  // The size of the next block, when the current one cannot hold a request
  // (at least the request). The decoder sets it to a bound of what the rest
  // of the file can need, so that one block is the usual case.
  void set_next_block(size_t bytes) { next_block_ = bytes; }

  // n uninitialised T (trivially copyable) as an empty borrowed PodArray of that capacity.
  template <class T>
  PodArray<T> array(size_t n) {
    static_assert(alignof(T) <= alignof(std::max_align_t));
    if (n == 0) return {};
    return PodArray<T>::borrowed(static_cast<T*>(allocate(n * sizeof(T), alignof(T))), n);
  }
  // n uninitialised bytes aligned to `align` (at most max_align_t), for a
  // caller that carves several arrays from one request.
  std::byte* bytes(size_t n, size_t align) { return static_cast<std::byte*>(allocate(n, align)); }

  size_t blocks() const;
  size_t capacity() const;  // bytes in all blocks, headers excluded
  size_t used() const { return spent_ + used_; }  // bytes handed out, alignment included

 private:
  struct alignas(std::max_align_t) Block {
    Block* prev;
    size_t size;  // bytes after the header
    std::byte* bytes() { return reinterpret_cast<std::byte*>(this + 1); }
  };

  void* allocate(size_t bytes, size_t align) {
    const size_t at = (used_ + align - 1) & ~(align - 1);
    if (top_ && at <= top_->size && bytes <= top_->size - at) {
      used_ = at + bytes;
      return top_->bytes() + at;
    }
    return allocate_block(bytes);
  }
  void* allocate_block(size_t bytes);
  void release();

  Block* top_ = nullptr;  // the last block; each links to the one before
  size_t used_ = 0;       // bytes taken from the last block, alignment included
  size_t spent_ = 0;      // bytes taken from the blocks before it
  size_t next_block_ = 0;
};

}  // namespace cvrsplat::core
