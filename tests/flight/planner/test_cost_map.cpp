// CostMap: the D*+ per-cell cost (paper Sec. "Incrementally Built Map Based
// Planning") against hand-computed values, and incremental updates against
// a fresh build.
#include <gtest/gtest.h>

#include <random>

#include "planner/cost_map.hpp"
#include "test_maps.hpp"

namespace mcq::planner {
namespace {
using Eigen::Vector3d;
using test::fillBox;

CostConfig riskOnly() {
  CostConfig c;
  c.resolution_m = 0.4;
  c.cost_unknown = 5.0;
  c.cost_occupied = 100.0;
  c.risk_radius_vox = 5;
  c.vehicle_radius_m = 0.0;
  c.bound_margin_m = 3.0;
  return c;
}

TEST(PlannerCostMap, FreeUnknownOccupiedAndRiskValues) {
  octomap::OcTree tree(0.2);
  fillBox(tree, Vector3d(-4, -4, -4), Vector3d(4, 4, 4), false);
  // One fine voxel occupied: its 0.4 m parent cell (0,0,0) must read occupied.
  tree.setNodeValue(tree.coordToKey(0.1, 0.1, 0.1), 2.0f);
  CostMap m(riskOnly());
  m.build(tree);
  EXPECT_EQ(m.state({0, 0, 0}), CellState::kOccupied);
  EXPECT_EQ(m.state({1, 0, 0}), CellState::kFree);
  EXPECT_EQ(m.state({10, 0, 0}), CellState::kUnknown);  // x = 4.2 m, outside the free box
  EXPECT_EQ(m.occupiedCount(), 1u);
  // C + C_u/(d+1) for d < r = 5 (d in cells, Euclidean).
  EXPECT_DOUBLE_EQ(m.cost({0, 0, 0}), 100.0 + 5.0);
  EXPECT_DOUBLE_EQ(m.cost({3, 0, 0}), 1.0 + 5.0 / 4.0);
  EXPECT_DOUBLE_EQ(m.cost({0, -4, 0}), 1.0 + 5.0 / 5.0);
  EXPECT_NEAR(m.cost({2, 2, 1}), 1.0 + 5.0 / 4.0, 1e-6);  // d = 3
  EXPECT_NEAR(m.cost({2, 2, 2}), 1.0 + 5.0 / (std::sqrt(12.0) + 1.0), 1e-6);
  EXPECT_DOUBLE_EQ(m.cost({5, 0, 0}), 1.0);   // d = r: no risk
  EXPECT_DOUBLE_EQ(m.cost({10, 0, 0}), 5.0);  // unknown: C_u
  // Search bound = known bbox (+-4 m) + 3 m margin: x = 7.4 in, 7.8 out.
  EXPECT_TRUE(m.inBound(m.cellOf(Vector3d(6.9, 0, 0))));
  EXPECT_FALSE(m.inBound(m.cellOf(Vector3d(7.3, 0, 0))));
  EXPECT_EQ(m.cost(m.cellOf(Vector3d(7.3, 0, 0))), CostMap::kInf);
  // Edge cost: length * mean cell cost.
  EXPECT_DOUBLE_EQ(m.edgeCost({4, 0, 0}, m.cost({4, 0, 0}), {5, 0, 0}, m.cost({5, 0, 0})),
                   0.4 * 0.5 * (2.0 + 1.0));
  EXPECT_DOUBLE_EQ(m.edgeCost({5, 1, 1}, 1.0, {6, 2, 2}, 1.0), 0.4 * std::sqrt(3.0));
}

TEST(PlannerCostMap, VehicleRadiusBlocksCellsWithoutClearance) {
  octomap::OcTree tree(0.2);
  fillBox(tree, Vector3d(-4, -4, -4), Vector3d(4, 4, 4), false);
  tree.setNodeValue(tree.coordToKey(0.1, 0.1, 0.1), 2.0f);
  CostConfig c = riskOnly();
  c.vehicle_radius_m = 1.0;  // blocked when centre distance < 1.0 + 0.2 m = 3 cells
  CostMap m(c);
  m.build(tree);
  EXPECT_EQ(m.cost({0, 0, 0}), CostMap::kInf);
  EXPECT_EQ(m.cost({2, 2, 0}), CostMap::kInf);  // d^2 = 8
  EXPECT_EQ(m.cost({0, 0, 2}), CostMap::kInf);
  EXPECT_DOUBLE_EQ(m.cost({3, 0, 0}), 1.0 + 5.0 / 4.0);  // d = 3: clearance 1.0 m
  EXPECT_DOUBLE_EQ(m.cost({2, 2, 1}), 1.0 + 5.0 / 4.0);
}

TEST(PlannerCostMap, RejectsBadConfigAndResolution) {
  CostConfig c;
  c.resolution_m = -1.0;
  EXPECT_THROW(CostMap{c}, PlannerConfigError);
  c = CostConfig{};
  c.cost_unknown = 0.5;
  EXPECT_THROW(CostMap{c}, PlannerConfigError);
  c = CostConfig{};
  c.resolution_m = 0.3;  // not 0.2 * 2^k
  CostMap m(c);
  octomap::OcTree tree(0.2);
  try {
    m.build(tree);
    FAIL() << "expected PlannerConfigError";
  } catch (const PlannerConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution_m"), std::string::npos);
  }
}

TEST(PlannerCostMap, PrunedFreeAndOccupiedNodesAreRead) {
  // Aligned 1.6 m boxes collapse into pruned inner nodes above the planning depth.
  octomap::OcTree tree(0.2);
  fillBox(tree, Vector3d(0, 0, 0), Vector3d(1.6, 1.6, 1.6), true);
  fillBox(tree, Vector3d(1.6, 0, 0), Vector3d(3.2, 1.6, 1.6), false);
  tree.prune();
  CostMap m(riskOnly());
  m.build(tree);
  EXPECT_EQ(m.occupiedCount(), 64u);  // 4^3 planning cells
  EXPECT_EQ(m.state({2, 2, 2}), CellState::kOccupied);
  EXPECT_EQ(m.state({5, 2, 2}), CellState::kFree);
  EXPECT_EQ(m.distanceSq({4, 1, 1}), 1);
  EXPECT_EQ(m.distanceSq({2, 2, 2}), 0);  // interior of the block
}

// Random edits applied through update() must leave every cost equal to a
// cost map built from scratch on the edited map.
TEST(PlannerCostMap, IncrementalUpdateMatchesFreshBuild) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::mt19937_64 rng(seed);
    octomap::OcTree tree(0.2);
    fillBox(tree, Vector3d(-4, -4, 0), Vector3d(4, 0.4, 3.2), false);
    fillBox(tree, Vector3d(-4, -4, -0.4), Vector3d(4, 4, 0), true);  // floor fixes the bbox
    fillBox(tree, Vector3d(-4, -4, 3.2), Vector3d(4, 4, 3.6), true);
    fillBox(tree, Vector3d(-0.8, -0.8, 0), Vector3d(0.8, 0.8, 1.2), true);
    CostConfig c = riskOnly();
    c.vehicle_radius_m = 0.6;
    CostMap inc(c);
    inc.build(tree);
    std::uniform_real_distribution<double> u(-3.6, 3.2), uz(0.0, 2.6), us(0.2, 1.0);
    std::uniform_int_distribution<int> kind(0, 2);
    for (int round = 0; round < 4; ++round) {
      std::vector<octomap::OcTreeKey> keys;
      for (int e = 0; e < 3; ++e) {
        const Vector3d lo(u(rng), u(rng), uz(rng));
        const Vector3d hi = lo + Vector3d(us(rng), us(rng), us(rng));
        const int k = kind(rng);
        fillBox(tree, lo, hi, k == 0, &keys);  // also turns unknown cells known
      }
      std::vector<CellIndex> changed;
      inc.update(keys, changed);
      CostMap fresh(c);
      fresh.build(tree);
      for (int x = -10; x < 10; ++x)
        for (int y = -10; y < 10; ++y)
          for (int z = 0; z < 8; ++z) {
            const CellIndex ci{x, y, z};
            ASSERT_EQ(inc.distanceSq(ci), fresh.distanceSq(ci))
                << "seed " << seed << " round " << round << " cell " << x << "," << y << ","
                << z;
            ASSERT_EQ(inc.cost(ci), fresh.cost(ci));
          }
    }
  }
}

// The cost cache holds whole 8^3 blocks; a block across the search bound
// must not keep "outside: inf" for cells that a later bound growth brings
// inside (they would stay untraversable until the block is evicted).
TEST(PlannerCostMap, BoundGrowthLeavesNoStaleCachedCost) {
  octomap::OcTree tree(0.2);
  fillBox(tree, Vector3d(-4, -3, 0), Vector3d(4, 3, 2.4), false);  // unknown around
  CostConfig c = riskOnly();
  c.bound_margin_m = 0.8;  // bound x <= 4.8 m: cell 11 inside, cell 13 outside
  CostMap m(c);
  m.build(tree);
  const CellIndex inside{11, 0, 3}, outside{13, 0, 3};  // one cache block (cells 8..15)
  EXPECT_EQ(m.cost(inside), c.cost_unknown);
  EXPECT_EQ(m.cost(outside), CostMap::kInf);
  // Free space seen far beyond the bound: the bound grows past cell 13.
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(10, -1, 0.4), Vector3d(12, 1, 2.0), false, &keys);
  std::vector<CellIndex> changed;
  EXPECT_TRUE(m.update(keys, changed));
  CostMap fresh(c);
  fresh.build(tree);
  ASSERT_TRUE(m.inBound(outside));
  EXPECT_EQ(m.cost(outside), c.cost_unknown);
  EXPECT_EQ(m.cost(outside), fresh.cost(outside));
  for (int x = 10; x < 24; ++x) EXPECT_EQ(m.cost({x, 0, 3}), fresh.cost({x, 0, 3})) << "cell x " << x;
}

}  // namespace
}  // namespace mcq::planner
