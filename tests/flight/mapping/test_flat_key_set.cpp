#include <gtest/gtest.h>

#include <random>
#include <set>

#include "mapping/flat_key_set.hpp"
#include "mapping/key_utils.hpp"

namespace mcq::mapping {

TEST(FlatKeySet, MatchesStdSetThroughGrowthAndClear) {
  FlatKeySet s(16);
  std::set<std::uint64_t> ref;
  std::mt19937_64 rng(1);
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 5000; ++i) {
      const std::uint64_t k = rng() & 0xFFFFFull;  // many duplicates
      EXPECT_EQ(s.insert(k), ref.insert(k).second);
    }
    EXPECT_EQ(s.size(), ref.size());
    for (std::uint64_t k = 0; k < 2000; ++k) EXPECT_EQ(s.contains(k), ref.count(k) == 1);
    s.clear();
    ref.clear();
    EXPECT_FALSE(s.contains(rng() & 0xFFFFFull));
  }
}

TEST(KeyUtils, PackRoundTripAndMortonOrderFollowsChildIndex) {
  const octomap::OcTreeKey k(40000, 123, 65535);
  EXPECT_EQ(unpackKey(packKey(k)), k);
  // The 3-bit group of level b is computeChildIdx(key, b).
  for (unsigned b = 0; b < 16; ++b) {
    EXPECT_EQ((mortonCode(k) >> (3 * b)) & 7u, octomap::computeChildIdx(k, static_cast<int>(b)))
        << "level " << b;
  }
}

}  // namespace mcq::mapping
