// PodArray and Arena (core/arena.h): borrowed storage, growth out of the
// arena, deep copies, moves that keep views valid, blocks past the first.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

#include "core/arena.h"

using namespace cvrsplat;

namespace {

bool inside(const core::Arena& a, const void* p, const void* first) {
  const auto* b = static_cast<const std::byte*>(p);
  const auto* f = static_cast<const std::byte*>(first);
  return b >= f && b < f + a.capacity();
}

}  // namespace

TEST(PodArray, BorrowedUntilItGrows) {
  core::Arena arena;
  arena.set_next_block(1024);
  auto a = arena.array<int16_t>(4);
  EXPECT_TRUE(a.borrowed());
  EXPECT_EQ(a.size(), 0u);
  EXPECT_EQ(a.capacity(), 4u);
  const int16_t* storage = a.data();
  for (int16_t v : {1, 2, 3, 4}) a.push_back(v);
  EXPECT_EQ(a.data(), storage);  // within its capacity: still the arena's
  a.push_back(5);                // past it: copied into a buffer of its own
  EXPECT_FALSE(a.borrowed());
  EXPECT_NE(a.data(), storage);
  EXPECT_EQ(a, (core::PodArray<int16_t>{1, 2, 3, 4, 5}));
}

TEST(PodArray, CopiesOwnMovesKeepTheView) {
  core::Arena arena;
  auto a = arena.array<uint8_t>(3);
  a.resize(3);
  a[0] = 7, a[1] = 8, a[2] = 9;
  const core::PodArray<uint8_t> copy = a;
  EXPECT_FALSE(copy.borrowed());
  EXPECT_NE(copy.data(), a.data());
  EXPECT_EQ(copy, a);
  const uint8_t* view = a.data();
  core::PodArray<uint8_t> moved = std::move(a);
  EXPECT_TRUE(moved.borrowed());
  EXPECT_EQ(moved.data(), view);
  EXPECT_TRUE(a.empty());  // NOLINT(bugprone-use-after-move): moved-from is empty
  EXPECT_EQ(a.data(), nullptr);
}

TEST(PodArray, ResizeWithValueAndAssign) {
  core::PodArray<uint16_t> a;
  a.resize(2, 5);
  a.resize(4, 6);
  EXPECT_EQ(a, (core::PodArray<uint16_t>{5, 5, 6, 6}));
  a.assign(3, 1);
  EXPECT_EQ(a, (core::PodArray<uint16_t>{1, 1, 1}));
  const uint16_t src[] = {9, 8};
  a.assign(src, src + 2);
  EXPECT_EQ(a, (core::PodArray<uint16_t>{9, 8}));
  a.push_back(a[0]);  // an element of its own, across a reallocation
  EXPECT_EQ(a.back(), 9);
  EXPECT_THROW((void)a.at(3), std::out_of_range);
}

TEST(Arena, MovingKeepsEveryViewValid) {
  core::Arena arena;
  arena.set_next_block(64);
  auto a = arena.array<int32_t>(8);
  a.resize(8, 42);
  const void* first = a.data();
  core::Arena moved = std::move(arena);
  EXPECT_EQ(arena.blocks(), 0u);  // NOLINT(bugprone-use-after-move)
  EXPECT_EQ(moved.blocks(), 1u);
  EXPECT_TRUE(inside(moved, a.data(), first));
  core::PodArray<int32_t> expected;
  expected.assign(8, 42);
  EXPECT_EQ(a, expected);
}

TEST(Arena, RequestsPastTheBlockOpenAnother) {
  core::Arena arena;
  arena.set_next_block(16);
  auto a = arena.array<uint8_t>(10);
  auto b = arena.array<uint8_t>(10);  // 20 > 16: a second block, twice the first
  EXPECT_EQ(arena.blocks(), 2u);
  EXPECT_EQ(arena.capacity(), 16u + 32u);
  EXPECT_EQ(arena.used(), 20u);
  auto big = arena.array<uint64_t>(100);  // larger than doubling: its own size
  EXPECT_EQ(arena.blocks(), 3u);
  EXPECT_GE(arena.capacity(), 16u + 32u + 800u);
  EXPECT_TRUE(a.borrowed() && b.borrowed() && big.borrowed());
  EXPECT_TRUE(arena.array<int16_t>(0).data() == nullptr);  // nothing to carve
}

TEST(Arena, CopyIsEmpty) {
  core::Arena arena;
  (void)arena.array<int16_t>(4);
  const core::Arena copy = arena;  // NOLINT(performance-unnecessary-copy-initialization)
  EXPECT_EQ(copy.blocks(), 0u);
  EXPECT_EQ(arena.blocks(), 1u);
}
