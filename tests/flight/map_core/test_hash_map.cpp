#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <vector>

#include "map_core/hash_map.hpp"
#include "map_core/key_set.hpp"

namespace mcq::map_core {

TEST(HashMap, MatchesStdMapThroughInsertsErasesAndGrowth) {
  HashMap<int> m(16);
  std::map<std::uint64_t, int> ref;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 40000; ++i) {
    const std::uint64_t k = rng() & 0x3FFFull;  // many collisions and repeats
    if (rng() % 3 == 0) {
      EXPECT_EQ(m.erase(k), ref.erase(k) == 1);
    } else {
      auto [v, inserted] = m.insert(k, i);
      auto [it, ref_inserted] = ref.emplace(k, i);
      EXPECT_EQ(inserted, ref_inserted);
      EXPECT_EQ(*v, it->second);
    }
  }
  EXPECT_EQ(m.size(), ref.size());
  for (std::uint64_t k = 0; k < 0x4000; ++k) {
    const int* v = m.find(k);
    const auto it = ref.find(k);
    ASSERT_EQ(v != nullptr, it != ref.end()) << k;
    if (v) {
      EXPECT_EQ(*v, it->second);
    }
  }
  std::size_t visited = 0;
  m.forEach([&](std::uint64_t k, int v) {
    ++visited;
    EXPECT_EQ(ref.at(k), v);
  });
  EXPECT_EQ(visited, ref.size());
}

TEST(HashMap, ForEachOrderFollowsHashCapacityAndInsertionOrderOnly) {
  // Two maps fed the same keys in the same order visit them in the same
  // order, however they got there (a map that grew, and one built at the final
  // capacity, are laid out alike because a rehash re-inserts in slot order).
  HashMap<int> grown(16), sized(16);
  std::vector<std::uint64_t> keys;
  for (std::uint64_t i = 0; i < 1000; ++i) keys.push_back(i * 0x10001ull + (i % 7));
  for (std::uint64_t k : keys) grown.insert(k, 1);
  for (std::uint64_t k : keys) sized.insert(k, 1);
  EXPECT_EQ(grown.capacity(), 2048u);  // (size + 1) * 2 > capacity doubles it
  std::vector<std::uint64_t> a, b;
  grown.forEach([&](std::uint64_t k, int) { a.push_back(k); });
  sized.forEach([&](std::uint64_t k, int) { b.push_back(k); });
  EXPECT_EQ(a, b);
  // The slot of a key in an empty map of capacity 16 is the top 4 bits of
  // key * 0x9E3779B97F4A7C15 (Fibonacci hashing).
  HashMap<int> one(16);
  const std::uint64_t k1 = 12345, k2 = 999;
  one.insert(k1, 0);
  one.insert(k2, 0);
  std::vector<std::uint64_t> order;
  one.forEach([&](std::uint64_t k, int) { order.push_back(k); });
  const auto slot = [](std::uint64_t k) { return (k * 0x9E3779B97F4A7C15ull) >> 60; };
  ASSERT_NE(slot(k1), slot(k2));
  EXPECT_EQ(order.front(), slot(k1) < slot(k2) ? k1 : k2);
}

TEST(HashMap, ClearKeysAndResetEmptyTheMap) {
  HashMap<std::uint8_t> m(1024);
  std::vector<std::uint64_t> keys;
  for (std::uint64_t i = 0; i < 60; ++i) {
    keys.push_back(i * 977);
    m.insert(i * 977, 1);
  }
  m.clearKeys(keys.begin(), keys.end());
  EXPECT_TRUE(m.empty());
  for (std::uint64_t k : keys) EXPECT_EQ(m.find(k), nullptr);
  m.insert(5, 2);
  EXPECT_EQ(*m.find(5), 2);
  for (std::uint64_t i = 0; i < 5000; ++i) m.insert(i, 0);
  EXPECT_GT(m.memoryBytes(), 5000u * 16u);
  m.reset(16);
  EXPECT_TRUE(m.empty());
  EXPECT_EQ(m.capacity(), 16u);
  EXPECT_EQ(m.find(5), nullptr);
}

TEST(HashMap, AnEmptyValueTakesNoRoom) {
  struct NoValue {};
  EXPECT_EQ(HashMap<NoValue>(16).memoryBytes(), 16u * sizeof(std::uint64_t));
  EXPECT_EQ(HashMap<std::uint32_t>(16).memoryBytes(), 16u * 16u);  // key and value side by side
}

TEST(KeySet, MatchesStdSetThroughGrowthAndClearAndKeepsInsertionOrder) {
  KeySet s(16);
  std::set<std::uint64_t> ref;
  std::mt19937_64 rng(1);
  for (int round = 0; round < 3; ++round) {
    std::vector<std::uint64_t> order;
    for (int i = 0; i < 5000; ++i) {
      const std::uint64_t k = rng() & 0xFFFFFull;  // many duplicates
      const bool fresh = ref.insert(k).second;
      EXPECT_EQ(s.insert(k), fresh);
      if (fresh) order.push_back(k);
    }
    EXPECT_EQ(s.size(), ref.size());
    EXPECT_EQ(s.keys(), order);
    for (std::uint64_t k = 0; k < 2000; ++k) EXPECT_EQ(s.contains(k), ref.count(k) == 1);
    s.clear();
    ref.clear();
    EXPECT_TRUE(s.empty());
    EXPECT_FALSE(s.contains(order.front()));
  }
}

}  // namespace mcq::map_core
