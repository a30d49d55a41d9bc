#include <gtest/gtest.h>

#include <map>
#include <random>
#include <vector>

#include "map_core/block_index.hpp"

namespace mcq::map_core {

TEST(BlockIndex, MatchesAReferenceThroughInsertsErasesAndClears) {
  BlockIndex<> index(16);
  std::map<std::uint64_t, std::uint32_t> ref;
  std::vector<std::uint32_t> released;  // the reference's free slots, last first
  std::uint32_t next = 0;
  std::mt19937 rng(3);
  for (int i = 0; i < 30000; ++i) {
    // Blocks near each other (the cache) and far (the table).
    const CellIndex b{static_cast<int>(rng() % 24) - 12, static_cast<int>(rng() % 24) - 12,
                      static_cast<int>(rng() % 6)};
    const std::uint64_t k = packCell(b);
    const int op = static_cast<int>(rng() % 10);
    if (op < 5) {
      bool added = false;
      const std::uint32_t slot = index.insert(k, added);
      const auto it = ref.find(k);
      EXPECT_EQ(added, it == ref.end());
      if (it == ref.end()) {
        std::uint32_t want = next;
        if (released.empty()) {
          ++next;
        } else {
          want = released.back();
          released.pop_back();
        }
        EXPECT_EQ(slot, want);
        ref[k] = slot;
      } else {
        EXPECT_EQ(slot, it->second);
      }
    } else if (op < 8) {
      const std::uint32_t* s = index.find(k);
      const auto it = ref.find(k);
      ASSERT_EQ(s != nullptr, it != ref.end());
      if (s) {
        EXPECT_EQ(*s, it->second);
      }
    } else {
      const auto it = ref.find(k);
      EXPECT_EQ(index.erase(k), it != ref.end());
      if (it != ref.end()) {
        released.push_back(it->second);
        ref.erase(it);
      }
      EXPECT_EQ(index.find(k), nullptr);  // also gone from the cache
    }
    if (i % 7000 == 6999) {
      index.clear();
      ref.clear();
      released.clear();
      next = 0;
    }
    EXPECT_EQ(index.size(), ref.size());
  }
  for (const auto& [k, slot] : ref) EXPECT_EQ(index.keyOf(slot), k);
  EXPECT_EQ(index.slots(), next);
}

TEST(BlockIndex, NeighbouringBlocksTakeDistinctCacheEntries) {
  // 8 x 8 x 4 neighbouring blocks never evict each other from the cache.
  std::vector<bool> taken(256, false);
  for (int x = -4; x < 4; ++x)
    for (int y = 10; y < 18; ++y)
      for (int z = -2; z < 2; ++z) {
        const std::size_t c = CellBlockKeys::cacheSlot(packCell({x, y, z}));
        ASSERT_LT(c, 256u);
        EXPECT_FALSE(taken[c]) << x << " " << y << " " << z;
        taken[c] = true;
      }
  std::vector<bool> morton(256, false);
  for (std::uint64_t code = 0x5000; code < 0x5100; ++code) {
    const std::size_t c = MortonBlockKeys::cacheSlot(code);
    EXPECT_FALSE(morton[c]);
    morton[c] = true;
  }
}

TEST(BlockIndex, ClearStartsTheSlotsAgainAndForgetsEveryBlock) {
  BlockIndex<MortonBlockKeys> index;
  bool added = false;
  for (std::uint64_t k = 0; k < 3000; ++k) EXPECT_EQ(index.insert(k * 4099, added), k);
  index.clear();
  EXPECT_EQ(index.size(), 0u);
  EXPECT_EQ(index.slots(), 0u);
  for (std::uint64_t k = 0; k < 3000; ++k) EXPECT_EQ(index.find(k * 4099), nullptr);
  EXPECT_EQ(index.insert(77, added), 0u);
  EXPECT_TRUE(added);
}

}  // namespace mcq::map_core
