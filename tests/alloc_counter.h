// Counts every byte requested from operator new in the test binary that
// links alloc_counter.cpp (it replaces the global operator new/delete), so a
// test can assert a memory bound by allocation rather than by time. Image
// buffers (calloc, render/image.h) are added.
#pragma once

#include <cstdint>

namespace cvrsplat::test {

uint64_t allocated_bytes();  // total since the program started; never decreases

}  // namespace cvrsplat::test
