#include <gtest/gtest.h>

#include <set>

#include "map_core/keys.hpp"

namespace mcq::map_core {

TEST(Keys, PackRoundTripAndMortonOrderFollowsChildIndex) {
  const octomap::OcTreeKey k(40000, 123, 65535);
  EXPECT_EQ(unpackKey(packKey(k)), k);
  EXPECT_EQ(keyFromMorton(mortonCode(k)), k);
  EXPECT_EQ(mortonFromPacked(packKey(k)), mortonCode(k));
  // The 3-bit group of level b is computeChildIdx(key, b).
  for (unsigned b = 0; b < 16; ++b) {
    EXPECT_EQ((mortonCode(k) >> (3 * b)) & 7u, octomap::computeChildIdx(k, static_cast<int>(b)))
        << "level " << b;
  }
  EXPECT_NE(packKey(octomap::OcTreeKey(65535, 65535, 65535)), kNoKey);
}

TEST(Keys, CellPackingRoundTripsNegativeCellsAndNeighbourDeltasAreConstant) {
  for (const CellIndex c : {CellIndex{0, 0, 0}, CellIndex{-1, 5, -70000}, CellIndex{(1 << 20) - 1, -(1 << 20), 3}})
    EXPECT_EQ(unpackCell(packCell(c)), c);
  // The planners step to a neighbour by adding packCell(c + d) - packCell(c).
  const CellIndex d{1, -1, 1};
  const std::uint64_t delta = packCell(CellIndex{10, 10, 10} + d) - packCell({10, 10, 10});
  EXPECT_EQ(packCell(CellIndex{-300, 42, -7} + d), packCell({-300, 42, -7}) + delta);
}

TEST(Keys, BlockOfFloorsNegativeCellsAndIndexInBlockIsXMajor) {
  EXPECT_EQ(blockOf({-1, -8, -9}), (CellIndex{-1, -1, -2}));
  EXPECT_EQ(blockOf({7, 8, 0}), (CellIndex{0, 1, 0}));
  EXPECT_EQ(indexInBlock(1, 0, 0), 64u);
  EXPECT_EQ(indexInBlock(0, 1, 0), 8u);
  EXPECT_EQ(indexInBlock(0, 0, 1), 1u);
  EXPECT_EQ(indexInBlock(CellIndex{-1, -1, -1}), kBlockCells - 1);
  // Every cell of a block has its own index; OcTree keys and cells agree.
  std::set<std::size_t> seen;
  for (std::uint16_t x = 8; x < 16; ++x)
    for (std::uint16_t y = 16; y < 24; ++y)
      for (std::uint16_t z = 0; z < 8; ++z) {
        const octomap::OcTreeKey k(x, y, z);
        seen.insert(indexInBlock(k));
        EXPECT_EQ(blockKey(k), blockKey(CellIndex{x, y, z}));
        EXPECT_EQ(blockKey(k), packCell({1, 2, 0}));
      }
  EXPECT_EQ(seen.size(), kBlockCells);
}

}  // namespace mcq::map_core
