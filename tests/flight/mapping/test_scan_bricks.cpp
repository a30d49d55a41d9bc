#include <gtest/gtest.h>

#include <random>
#include <set>

#include "map_core/keys.hpp"
#include "mapping/scan_bricks.hpp"

namespace mcq::mapping {
namespace {

octomap::OcTreeKey key(unsigned a, unsigned b, unsigned c) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(a), static_cast<octomap::key_type>(b),
                            static_cast<octomap::key_type>(c));
}

bool bitOf(const std::uint64_t* words, std::uint32_t bit) { return (words[bit >> 6] >> (bit & 63u)) & 1u; }

TEST(ScanBricks, CellBitIsTheLowMortonBitsAndBricksSortDepthFirst) {
  ScanBricks s;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<unsigned> u(32700, 32840);
  std::set<std::uint64_t> mortons;
  for (int i = 0; i < 2000; ++i) {
    const auto k = key(u(rng), u(rng), u(rng));
    s.setFree(k);
    mortons.insert(map_core::mortonCode(k));
  }
  s.finalize();
  // Listing bricks in order and bits in order gives every cell in Morton order.
  std::vector<std::uint64_t> listed;
  for (const auto& e : s.sorted()) {
    EXPECT_TRUE(e.has_free);
    EXPECT_FALSE(e.has_occupied);
    for (std::uint32_t bit = 0; bit < ScanBricks::kCells; ++bit)
      if (bitOf(s.brick(e.slot).free, bit)) listed.push_back((e.code << 12) | bit);
  }
  EXPECT_EQ(listed, std::vector<std::uint64_t>(mortons.begin(), mortons.end()));
}

TEST(ScanBricks, OccupiedWinsEmptyBricksAreNotListedAndClearForgetsAll) {
  ScanBricks s;
  const auto a = key(32768, 32768, 32768), b = key(32769, 32768, 32768);
  s.setFree(a);
  s.setFree(b);
  EXPECT_TRUE(s.setOccupied(b));
  EXPECT_FALSE(s.setOccupied(b));
  s.freeWords(ScanBricks::brickCode(map_core::mortonCode(key(40000, 40000, 40000))));  // touched, empty
  EXPECT_EQ(s.brickCount(), 2u);
  EXPECT_EQ(s.finalize(), 1u) << "b is occupied, not free";
  ASSERT_EQ(s.sorted().size(), 1u);
  const auto& br = s.brick(s.sorted()[0].slot);
  EXPECT_TRUE(bitOf(br.free, ScanBricks::cellBit(map_core::mortonCode(a))));
  EXPECT_FALSE(bitOf(br.free, ScanBricks::cellBit(map_core::mortonCode(b))));
  EXPECT_TRUE(bitOf(br.occupied, ScanBricks::cellBit(map_core::mortonCode(b))));
  s.clear();
  EXPECT_EQ(s.brickCount(), 0u);
  EXPECT_EQ(s.find(ScanBricks::brickCode(map_core::mortonCode(a))), nullptr);
  s.setFree(b);  // a reused brick starts empty
  EXPECT_EQ(s.finalize(), 1u);
  EXPECT_FALSE(bitOf(s.brick(s.sorted()[0].slot).occupied, ScanBricks::cellBit(map_core::mortonCode(b))));
}

TEST(ScanBricks, RemoveKnownDropsOnlyMatchingUpdatesAndEmptiedBricks) {
  ScanBricks known, scan;
  const auto f1 = key(32768, 32768, 32768), f2 = key(32770, 32768, 32768);
  const auto o1 = key(32771, 32768, 32768), far = key(33000, 33000, 33000);
  known.set(map_core::mortonCode(f1), false);
  known.set(map_core::mortonCode(o1), true);
  known.set(map_core::mortonCode(far), true);  // far's brick: only an occupied cell
  known.clear(map_core::mortonCode(far), true);  // and cleared again
  scan.setFree(f1);
  scan.setFree(f2);
  scan.setFree(o1);  // free in the scan, occupied in known: kept
  scan.setOccupied(far);
  scan.finalize();
  EXPECT_EQ(scan.removeKnown(known), 1u);
  ASSERT_EQ(scan.sorted().size(), 2u);
  std::size_t free_left = 0;
  for (const auto& e : scan.sorted())
    for (std::uint32_t bit = 0; bit < ScanBricks::kCells; ++bit)
      free_left += bitOf(scan.brick(e.slot).free, bit);
  EXPECT_EQ(free_left, 2u);  // f2 and o1
}

TEST(ScanBricks, GrowsPastItsInitialTable) {
  ScanBricks s;
  for (unsigned i = 0; i < 5000; ++i) s.setFree(key(32768 + 16 * (i % 100), 32768 + 16 * (i / 100), 32768));
  EXPECT_EQ(s.brickCount(), 5000u);
  EXPECT_EQ(s.finalize(), 5000u);
  for (unsigned i = 0; i < 5000; ++i)
    ASSERT_NE(s.find(ScanBricks::brickCode(map_core::mortonCode(key(32768 + 16 * (i % 100), 32768 + 16 * (i / 100), 32768)))),
              nullptr);
}

}  // namespace
}  // namespace mcq::mapping
