// prepare_view through a PrepareCache (render/prepare_cache.h) against
// prepare_view alone: on every real file × 8 facings × frames 0 and last ×
// zooms 0 and 16 × the engine and lambert light models, the prepared view
// is the same field for field, whether the cache misses (first pass), hits
// (second pass) or is full (nothing kept); and the objects' extent bounds a
// view takes with them equal object_extent_bound of the view prepared alone.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>

#include "render/extent_bound.h"
#include "render/prepare.h"
#include "render/prepare_cache.h"
#include "tests/real_views.h"

namespace cvrsplat {
namespace {

template <class T, size_t N>
bool same(const T (&a)[N], const T (&b)[N]) {
  return std::memcmp(a, b, sizeof a) == 0;
}

// A colour table as the kernels read it: 24 levels × 256 colours and the padding.
constexpr size_t kTable = 24 * 256 + render::kColourTablePad;

// Every field a kernel reads, bit for bit; colour tables by content (a
// cache's view points at the cache's copies), level tables as offsets into
// their view's own (OWN_LEVELS: the light model fills level_tables).
bool same_view(const render::PreparedView& a, const render::PreparedView& b, bool own_levels, std::string& why) {
  if (a.objects.size() != b.objects.size() || a.chains.size() != b.chains.size()) {
    why = "object or chain count";
    return false;
  }
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const render::PreparedObject &x = a.objects[i], &y = b.objects[i];
    const bool fields =
        x.lod == y.lod && x.part == y.part && x.object == y.object && x.lod_index == y.lod_index &&
        x.slot == y.slot && std::memcmp(&x.matrix, &y.matrix, sizeof x.matrix) == 0 &&
        std::memcmp(&x.location, &y.location, sizeof x.location) == 0 && same(x.P, y.P) && same(x.t, y.t) &&
        same(x.mr, y.mr) &&
        x.small == y.small && x.light.a1L == y.light.a1L && x.light.a2L == y.light.a2L &&
        (own_levels ? x.level_of_normal - a.level_tables.data() == y.level_of_normal - b.level_tables.data()
                    : x.level_of_normal == y.level_of_normal) &&
        x.first_chain == y.first_chain &&
        x.chain_count == y.chain_count && std::memcmp(&x.cover_half_x, &y.cover_half_x, 4) == 0 &&
        std::memcmp(&x.cover_half_y, &y.cover_half_y, 4) == 0 &&
        std::memcmp(x.colour_table, y.colour_table, kTable) == 0;
    if (!fields) {
      why = "object " + std::to_string(i);
      return false;
    }
  }
  for (size_t c = 0; c < a.chains.size(); ++c) {
    const render::ChainStart &x = a.chains[c], &y = b.chains[c];
    if (x.x != y.x || x.y != y.y || x.z != y.z || !same(x.pos, y.pos) || x.first != y.first ||
        x.count != y.count) {
      why = "chain " + std::to_string(c);
      return false;
    }
  }
  if (own_levels && a.level_tables != b.level_tables) {
    why = "level tables";
    return false;
  }
  return true;
}

TEST(PrepareCache, EqualsPreparingAloneOnEveryRealView) {
  // Keys hold model addresses and each file's model may take the last one's:
  // a cache per file, as the models must outlive it (prepare_cache.h).
  std::optional<render::PrepareCache> cache;
  render::PrepareCache full(0);
  render::PreparedView alone, cached;
  int views = 0, wrong = 0;
  size_t kept = 0;
  const int files = test::for_each_real_view(
      {0, 16},
      [&](const std::string&, const core::Model&, const render::Scene&) {
        if (cache) kept += cache->bytes();
        cache.emplace();
      },
      [&](const std::string& path, const core::Model&, const render::Scene& scene, render::ViewSpec spec) {
        for (auto light : {render::LightModel::engine, render::LightModel::lambert}) {
          spec.light_model = light;
          render::prepare_view(scene, spec, render::game_cell(spec.zoom), alone);
          for (render::PrepareCache* c : {&*cache, &*cache, &full}) {  // a miss, a hit, nothing kept
            render::prepare_view(scene, spec, render::game_cell(spec.zoom), cached, {.cache = c});
            std::string why;
            if (!same_view(alone, cached, light != render::LightModel::engine, why) && ++wrong <= 5)
              ADD_FAILURE() << path << " zoom " << spec.zoom << " frame " << spec.frame << " facing "
                            << spec.facing << " light model " << int(light) << (c == &full ? " (full cache)" : "")
                            << ": " << why;
            ++views;
          }
        }
      });
  if (files == 0) GTEST_SKIP() << "real data absent (../shared/testdata/smac)";
  EXPECT_EQ(wrong, 0) << "of " << views << " views";
  EXPECT_GT(kept, 0u);
  EXPECT_EQ(full.bytes(), 0u);
}

bool same_box(const std::optional<render::PixelBox>& a, const std::optional<render::PixelBox>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->x0 == b->x0 && a->y0 == b->y0 && a->x1 == b->x1 && a->y1 == b->y1);
}

// The bounds a cache hands out were taken on the view that made the entry
// (another canvas: the game cell) and under both splat modes, whose
// footprints differ: each must equal the bound computed on the view itself.
TEST(PrepareCache, BoundsEqualThoseOfTheViewAloneOnEveryRealView) {
  std::optional<render::PrepareCache> cache;
  std::optional<render::LodBoxes> boxes;
  render::PrepareCache full(0);
  render::PreparedView alone, cached;
  std::vector<std::optional<render::PixelBox>> bounds;
  int objects = 0, wrong = 0;
  const int files = test::for_each_real_view(
      {0, 16},
      [&](const std::string&, const core::Model&, const render::Scene& scene) {
        cache.emplace();
        boxes.emplace(scene);
      },
      [&](const std::string& path, const core::Model&, const render::Scene& scene, render::ViewSpec spec) {
        for (auto splat : {render::SplatMode::engine, render::SplatMode::cover})
          for (render::PrepareCache* c : {&*cache, &*cache, &full, static_cast<render::PrepareCache*>(nullptr)}) {
            spec.splat = splat;
            // A canvas of its own for each pass: bounds are anchor-relative.
            const render::Canvas canvas{300, 200, 100 + objects % 7, 150};
            render::prepare_view(scene, spec, canvas, alone);
            render::prepare_view(scene, spec, render::game_cell(spec.zoom), cached,
                                 {.cache = c, .boxes = &*boxes, .bounds = &bounds});
            if (bounds.size() != alone.objects.size()) {
              if (++wrong <= 5) ADD_FAILURE() << path << ": " << bounds.size() << " bounds";
              continue;
            }
            for (size_t i = 0; i < bounds.size(); ++i, ++objects)
              if (!same_box(bounds[i], render::object_extent_bound(alone, alone.objects[i], *boxes)) &&
                  ++wrong <= 5)
                ADD_FAILURE() << path << " zoom " << spec.zoom << " frame " << spec.frame << " facing "
                              << spec.facing << " splat " << int(splat) << " object " << i;
          }
      });
  if (files == 0) GTEST_SKIP() << "real data absent (../shared/testdata/smac)";
  EXPECT_EQ(wrong, 0) << "of " << objects << " objects";
  EXPECT_GT(objects, 0);
}

TEST(PrepareCache, KeyFollowsEveryInputOfThePose) {
  core::Model m;
  render::ScenePart part{&m, nullptr, {}, -1, nullptr};
  render::ViewSpec spec;
  const auto k = render::PrepareCache::key(part, spec, 1.f);
  EXPECT_EQ(k, render::PrepareCache::key(part, spec, 1.f));
  EXPECT_NE(k, render::PrepareCache::key(part, spec, -1.f));
  render::ViewSpec other = spec;
  other.facing = 1;
  EXPECT_NE(k, render::PrepareCache::key(part, other, 1.f));
  other = spec;
  other.frame = 1;
  EXPECT_NE(k, render::PrepareCache::key(part, other, 1.f));
  other = spec;
  other.offset[2] = -0.f;  // the same poses as +0, yet another key: keys are bits, never wrongly equal
  EXPECT_NE(k, render::PrepareCache::key(part, other, 1.f));
  other = spec;
  other.light_model = render::LightModel::flat;
  EXPECT_NE(k, render::PrepareCache::key(part, other, 1.f));
  other = spec;
  other.splat = render::SplatMode::cover;  // the objects are the same, their bounds are not
  EXPECT_NE(k, render::PrepareCache::key(part, other, 1.f));
  render::ScenePart moved = part;
  moved.offset[0] = 1;
  EXPECT_NE(k, render::PrepareCache::key(moved, spec, 1.f));
  moved = part;
  moved.anim = &m;
  EXPECT_NE(k, render::PrepareCache::key(moved, spec, 1.f));
  moved = part;
  moved.frame = 0;  // the part's own frame 0 is spec frame 0's pose
  EXPECT_EQ(k, render::PrepareCache::key(moved, spec, 1.f));
}

}  // namespace
}  // namespace cvrsplat
