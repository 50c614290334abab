// Counts every byte allocated through operator new, for tests that assert
// memory by allocation counts rather than by time. Include it in exactly one
// source file of a test binary: it replaces the global operator new/delete
// (replacements may not be inline, so they are defined here once).
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace cvrsplat::test {
inline std::atomic<uint64_t> g_allocated{0};
}  // namespace cvrsplat::test

void* operator new(std::size_t n) {
  cvrsplat::test::g_allocated.fetch_add(n, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
