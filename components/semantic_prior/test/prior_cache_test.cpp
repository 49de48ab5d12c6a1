// The prior cache: hits by content (not identity), misses on any change of cells, geometry or
// stride, least-recently-used eviction at capacity.
#include "harc/semantic_prior/prior_cache.hpp"

#include <gtest/gtest.h>

namespace harc::semantic_prior {
namespace {

SemanticMap map_of(std::uint8_t fill) {
  SemanticMap m;
  m.width = 4;
  m.height = 3;
  m.cells.assign(12, fill);
  return m;
}

std::shared_ptr<const PriorMaps> priors_of(float v) {
  auto p = std::make_shared<PriorMaps>();
  p->speed = FloatGrid(3, 4, v);
  return p;
}

TEST(PriorCache, HitsByContentAndMissesOnAnyChange) {
  PriorCache cache(4);
  const SemanticMap a = map_of(0);
  EXPECT_EQ(cache.find(a, 32), nullptr);
  cache.insert(a, 32, priors_of(1.0f));
  const SemanticMap copy = map_of(0);  // another object, the same content
  ASSERT_NE(cache.find(copy, 32), nullptr);
  EXPECT_FLOAT_EQ(cache.find(copy, 32)->speed.values[0], 1.0f);
  EXPECT_EQ(cache.find(a, 16), nullptr);  // another stride
  SemanticMap changed = a;
  changed.cells[11] = 3;
  EXPECT_EQ(cache.find(changed, 32), nullptr);
  SemanticMap moved = a;
  moved.origin.x = 0.4;
  EXPECT_EQ(cache.find(moved, 32), nullptr);
  SemanticMap finer = a;
  finer.resolution = 0.2;
  EXPECT_EQ(cache.find(finer, 32), nullptr);
  SemanticMap reshaped = a;
  reshaped.width = 3;
  reshaped.height = 4;
  EXPECT_EQ(cache.find(reshaped, 32), nullptr);
  EXPECT_NE(map_content_hash(a, 32), map_content_hash(changed, 32));
  EXPECT_EQ(map_content_hash(a, 32), map_content_hash(copy, 32));
}

TEST(PriorCache, EvictsTheLeastRecentlyUsedAndReplacesTheSameKey) {
  PriorCache cache(2);
  cache.insert(map_of(0), 32, priors_of(0.0f));
  cache.insert(map_of(1), 32, priors_of(1.0f));
  ASSERT_NE(cache.find(map_of(0), 32), nullptr);  // 0 is now the most recent
  cache.insert(map_of(2), 32, priors_of(2.0f));   // evicts 1
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.evictions(), 1u);
  EXPECT_EQ(cache.find(map_of(1), 32), nullptr);
  EXPECT_NE(cache.find(map_of(0), 32), nullptr);
  EXPECT_NE(cache.find(map_of(2), 32), nullptr);
  cache.insert(map_of(2), 32, priors_of(5.0f));  // same key: replaced, nothing evicted
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.evictions(), 1u);
  EXPECT_FLOAT_EQ(cache.find(map_of(2), 32)->speed.values[0], 5.0f);
  EXPECT_THROW(PriorCache(0), InvalidArgument);
}

}  // namespace
}  // namespace harc::semantic_prior
