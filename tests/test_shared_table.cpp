// SharedTable (core/shared_table.h) and the decoded Model's palette and shade
// tables (core/model.h, Storage): views of the bytes the Model may keep,
// one copy from a span, copy on write, the same tables every way.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "core/chunks.h"
#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "core/shared_table.h"

using namespace cvrsplat;

namespace {

using Small = std::array<uint8_t, 4>;

// A one-voxel model whose palette and shade tables are a pattern.
std::vector<uint8_t> patterned_cvr() {
  core::Model m;
  for (int i = 0; i < core::kColours; ++i) m.palette[size_t(i)] = {uint8_t(i), uint8_t(255 - i), uint8_t(i ^ 0x5A)};
  for (size_t i = 0; i < m.shade.size(); ++i) m.shade[i] = uint8_t(i * 7);
  core::Object& o = m.objects.emplace_back();
  o.name = "cube";
  core::LodBlock& b = o.lods.emplace_back();
  b.flags = core::kFlagStop;
  b.bbox_extent = {1, 1, 1};
  b.voxels.x = {0}, b.voxels.y = {0}, b.voxels.z = {0};
  b.voxels.normal = {0}, b.voxels.colour = {12}, b.voxels.dir = {13};
  b.start = {-1, 0, 0};
  auto bytes = core::write_cvr(m);
  EXPECT_TRUE(bytes.ok()) << (bytes.ok() ? "" : bytes.error().to_string());
  return bytes.ok() ? std::move(bytes).value() : std::vector<uint8_t>{};
}

// The offset of the PALETTE_DATA payload in the bytes.
size_t palette_payload(const std::vector<uint8_t>& bytes) {
  auto tree = core::chunk_tree(bytes);
  EXPECT_TRUE(tree.ok());
  for (const auto& n : *tree)
    if (n.tag == core::kTagPaletteData) return size_t(n.offset) + core::kChunkHeader;
  ADD_FAILURE() << "no PALETTE_DATA";
  return 0;
}

}  // namespace

TEST(SharedTable, DefaultIsZeroAndWritesCopyOnce) {
  core::SharedTable<Small> t;
  EXPECT_FALSE(t.is_view());
  EXPECT_EQ(t.get(), (Small{0, 0, 0, 0}));
  t[1] = 9;
  const uint8_t* own = t.data();
  t[2] = 8;  // unshared and its own: written in place
  EXPECT_EQ(t.data(), own);
  EXPECT_EQ(t.get(), (Small{0, 9, 8, 0}));
  core::SharedTable<Small> fresh;
  EXPECT_EQ(fresh.get(), (Small{0, 0, 0, 0}));  // the zero constant was not written
}

TEST(SharedTable, CopiesShareUntilOneIsWritten) {
  core::SharedTable<Small> a(Small{1, 2, 3, 4});
  core::SharedTable<Small> b = a;
  EXPECT_EQ(std::as_const(a).data(), std::as_const(b).data());  // shared, not copied
  b[0] = 7;
  EXPECT_EQ(a.get(), (Small{1, 2, 3, 4}));
  EXPECT_EQ(b.get(), (Small{7, 2, 3, 4}));
  EXPECT_FALSE(a == b);
  b[0] = 1;
  EXPECT_TRUE(a == b);
  core::SharedTable<Small> moved = std::move(a);
  EXPECT_EQ(moved.get(), (Small{1, 2, 3, 4}));
  EXPECT_EQ(a.get(), (Small{0, 0, 0, 0}));  // NOLINT(bugprone-use-after-move): moved-from reads zero
}

TEST(SharedTable, ViewKeepsItsOwnerAliveAndIsNeverWritten) {
  auto owner = std::make_shared<const std::vector<uint8_t>>(std::vector<uint8_t>{5, 6, 7, 8, 9});
  auto t = core::SharedTable<Small>::view(owner, reinterpret_cast<const Small*>(owner->data() + 1));
  EXPECT_TRUE(t.is_view());
  EXPECT_EQ(owner.use_count(), 2);
  std::weak_ptr<const std::vector<uint8_t>> watch = owner;
  owner.reset();
  EXPECT_FALSE(watch.expired());  // the view keeps the bytes
  EXPECT_EQ(t.get(), (Small{6, 7, 8, 9}));
  const auto kept = watch.lock();
  t[0] = 0;  // copy on write: the viewed bytes stay as they were
  EXPECT_FALSE(t.is_view());
  EXPECT_EQ((*kept)[1], 6);
  EXPECT_EQ(t.get(), (Small{0, 7, 8, 9}));
}

TEST(SharedTable, DecodedTablesViewSharedOrMovedBytesAndCopyASpan) {
  const std::vector<uint8_t> bytes = patterned_cvr();
  ASSERT_FALSE(bytes.empty());
  const size_t at = palette_payload(bytes);

  auto from_span = core::read_cvr(bytes, "span");
  ASSERT_TRUE(from_span.ok()) << from_span.error().to_string();
  EXPECT_EQ(from_span->palette[3], (std::array<uint8_t, 3>{3, 252, 3 ^ 0x5A}));
  EXPECT_EQ(from_span->shade[5], uint8_t(35));

  auto shared = std::make_shared<const std::vector<uint8_t>>(bytes);
  auto from_shared = core::read_cvr(shared, "shared");
  ASSERT_TRUE(from_shared.ok()) << from_shared.error().to_string();
  EXPECT_TRUE(from_shared->palette.is_view());
  EXPECT_TRUE(from_shared->shade.is_view());
  EXPECT_EQ(std::as_const(from_shared->palette).data()->data(), shared->data() + at + 2);
  EXPECT_EQ(std::as_const(from_shared->shade).data(), shared->data() + at + core::kShadeOffset);
  EXPECT_EQ(shared.use_count(), 3);  // the two views
  EXPECT_TRUE(from_shared->palette == from_span->palette);
  EXPECT_TRUE(from_shared->shade == from_span->shade);

  // Not viewed: the span's bytes are the caller's.
  EXPECT_NE(std::as_const(from_span->shade).data(), bytes.data() + at + core::kShadeOffset);

  auto from_moved = core::read_cvr(std::vector<uint8_t>(bytes), "moved");
  ASSERT_TRUE(from_moved.ok()) << from_moved.error().to_string();
  EXPECT_TRUE(from_moved->shade.is_view());
  EXPECT_TRUE(from_moved->shade == from_span->shade);

  // A copy of the Model shares the tables; writing one leaves the input and the original alone.
  core::Model copy = *from_shared;
  copy.shade[5] = 1;
  EXPECT_EQ(from_shared->shade[5], uint8_t(35));
  EXPECT_EQ((*shared)[at + core::kShadeOffset + 5], uint8_t(35));
  EXPECT_EQ(copy.shade[5], uint8_t(1));

  // The Model outlives the caller's pointer: its tables keep the bytes.
  core::Model kept = std::move(from_shared).value();
  shared.reset();
  EXPECT_EQ(kept.palette[3], (std::array<uint8_t, 3>{3, 252, 3 ^ 0x5A}));
}

TEST(SharedTable, NoPaletteDataGivesZeroTables) {
  std::vector<uint8_t> bytes = {'C', 'V', 'R', 0, 8, 0, 0, 0};
  auto m = core::read_cvr(std::vector<uint8_t>(bytes));
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  EXPECT_FALSE(m->has_palette);
  EXPECT_FALSE(m->shade.is_view());
  for (uint8_t v : std::as_const(m->shade)) EXPECT_EQ(v, 0);
  for (const auto& rgb : std::as_const(m->palette)) EXPECT_EQ(rgb, (std::array<uint8_t, 3>{0, 0, 0}));
}
