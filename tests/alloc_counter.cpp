#include "tests/alloc_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

#include "render/image.h"

namespace {
std::atomic<uint64_t> g_allocated{0};
}  // namespace

// Every unaligned form is replaced, so whatever new allocates (the nothrow
// form too: std::stable_sort's temporary buffer uses it) the replaced delete
// frees with the same malloc; under ASan a form left to the runtime would be
// an alloc-dealloc mismatch.
namespace {
void* counted(std::size_t n) noexcept {
  g_allocated.fetch_add(n, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace cvrsplat::test {

// Image buffers come from calloc (render/image.h) and count themselves.
uint64_t allocated_bytes() { return g_allocated.load(std::memory_order_relaxed) + render::image_bytes_allocated(); }

}  // namespace cvrsplat::test
