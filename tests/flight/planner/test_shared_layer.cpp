// One cost layer shared by several D*+ planners (the exploration pipeline's
// goal and home searches), and the bounded cost cache: every search still
// gives A*'s cost from scratch, and a planner that missed a layer change
// searches afresh instead of repairing on stale costs.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "planner/astar.hpp"
#include "planner/dstar_plus.hpp"
#include "test_maps.hpp"

namespace mcq::planner {
namespace {
using Eigen::Vector3d;
using test::fillBox;

CostConfig cost(int cache_blocks = 2048) {
  CostConfig c;
  c.resolution_m = 0.4;
  c.risk_radius_vox = 3;
  c.vehicle_radius_m = 0.4;
  c.bound_margin_m = 0.8;
  c.cost_cache_blocks = cache_blocks;
  return c;
}

DStarPlus::Config dsConfig(int cache_blocks = 2048) {
  DStarPlus::Config c;
  c.cost = cost(cache_blocks);
  c.simplify = false;
  c.near_goal_fraction = 0.0;  // always repair
  return c;
}

AStarPlanner::Config asConfig() {
  AStarPlanner::Config c;
  c.cost = cost();
  c.simplify = false;
  return c;
}

void room(octomap::OcTree& t) {
  test::makeShell(t, Vector3d(-4, -4, 0), Vector3d(4, 4, 2.4));
  fillBox(t, Vector3d(-4, -4, 0), Vector3d(4, 1.2, 2.4), false);  // the rest unknown
  fillBox(t, Vector3d(-1, -3, 0), Vector3d(-0.2, 0.4, 1.8), true);
}

void expectAStarCost(DStarPlus& ds, bool ok, const Path& p, const octomap::OcTree& tree,
                     const Vector3d& start, const Vector3d& goal, const std::string& where) {
  AStarPlanner as(asConfig());
  Path pa;
  const bool ok_a = as.plan(tree, start, goal, pa);
  ASSERT_EQ(ok, ok_a) << where << " D*+: " << ds.lastStats().reason << " A*: " << as.lastStats().reason;
  if (ok) {
    EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost) << where;
  }
}

// Two planners, different goals, one layer updated once per edit; seeds with
// a one-block cache (every lookup evicts) and with the default cache.
TEST(PlannerSharedLayer, TwoPlannersOnOneLayerMatchAStarAfterRandomEdits) {
  int repairs = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int blocks = seed % 3 == 0 ? 1 : 2048;
    std::mt19937_64 rng(seed);
    octomap::OcTree tree(0.2);
    room(tree);
    auto layer = std::make_shared<CostMap>(cost(blocks));
    DStarPlus a(dsConfig(blocks), layer), b(dsConfig(blocks), layer);
    Vector3d start(-3.0, -3.0, 1.0);
    const Vector3d goal_a(3.0, -3.0, 1.0), goal_b(3.0, 0.6, 1.6);
    Path pa, pb;
    bool ok_a = a.plan(tree, start, goal_a, pa), ok_b = b.plan(tree, start, goal_b, pb);
    ASSERT_TRUE(ok_a && ok_b) << a.lastStats().reason << " / " << b.lastStats().reason;
    EXPECT_EQ(layer->builds(), 1u);  // the second plan() reused the layer
    std::uniform_real_distribution<double> u(-3.6, 3.2), uz(0.0, 2.0), us(0.2, 1.0);
    std::uniform_int_distribution<int> kind(0, 2);
    for (int round = 0; round < 5; ++round) {
      std::vector<octomap::OcTreeKey> keys;
      for (int e = 0; e < 3; ++e) {
        const Vector3d lo(u(rng), u(rng), uz(rng));
        fillBox(tree, lo, lo + Vector3d(us(rng), us(rng), us(rng)), kind(rng) == 0, &keys);
      }
      std::vector<CellIndex> changed;
      layer->update(keys, changed);
      a.costsChanged(changed);
      b.costsChanged(changed);
      if (round % 2 == 1 && ok_a && pa.waypoints_W.size() > 3) start = pa.waypoints_W[2];
      ok_a = a.replan(start, pa);
      repairs += a.lastStats().full_search ? 0 : 1;
      ok_b = b.replan(start, pb);
      repairs += b.lastStats().full_search ? 0 : 1;
      const std::string where = "seed " + std::to_string(seed) + " round " + std::to_string(round);
      expectAStarCost(a, ok_a, pa, tree, start, goal_a, where + " goal a");
      expectAStarCost(b, ok_b, pb, tree, start, goal_b, where + " goal b");
    }
    EXPECT_EQ(layer->builds(), 1u) << "seed " << seed << ": the shared layer was rebuilt";
  }
  EXPECT_GT(repairs, 60);  // of 120 replans: mostly real repairs, not fresh searches
}

TEST(PlannerSharedLayer, PlannerThatMissedAnUpdateSearchesAfresh) {
  octomap::OcTree tree(0.2);
  room(tree);
  auto layer = std::make_shared<CostMap>(cost());
  DStarPlus a(dsConfig(), layer), b(dsConfig(), layer);
  const Vector3d start(-3, -3, 1), goal(3, -3, 1);
  Path p;
  ASSERT_TRUE(a.plan(tree, start, goal, p));
  ASSERT_TRUE(b.plan(tree, start, goal, p));
  // A wall across the room; only `a` is told.
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(1.2, -4, 0), Vector3d(1.6, 0.0, 2.4), true, &keys);
  std::vector<CellIndex> changed;
  layer->update(keys, changed);
  a.costsChanged(changed);
  ASSERT_TRUE(a.replan(start, p));
  EXPECT_FALSE(a.lastStats().full_search);
  expectAStarCost(a, true, p, tree, start, goal, "told");
  const bool ok = b.replan(start, p);
  EXPECT_TRUE(b.lastStats().full_search);  // missed version -> fresh search
  expectAStarCost(b, ok, p, tree, start, goal, "not told");
  // updateCells() by one planner on the shared layer: the other one was not
  // told either.
  keys.clear();
  fillBox(tree, Vector3d(1.2, -4, 0), Vector3d(1.6, 0.0, 2.4), false, &keys);
  a.updateCells(tree, keys);
  ASSERT_TRUE(a.replan(start, p));
  EXPECT_FALSE(a.lastStats().full_search);
  ASSERT_TRUE(b.replan(start, p));
  EXPECT_TRUE(b.lastStats().full_search);
  expectAStarCost(b, true, p, tree, start, goal, "after updateCells by the other");
}

TEST(PlannerSharedLayer, RebuildByOnePlannerRestartsTheOther) {
  octomap::OcTree tree(0.2);
  room(tree);
  auto layer = std::make_shared<CostMap>(cost());
  DStarPlus a(dsConfig(), layer), b(dsConfig(), layer);
  const Vector3d start(-3, -3, 1), goal(3, -3, 1);
  Path p;
  ASSERT_TRUE(a.plan(tree, start, goal, p));
  ASSERT_TRUE(b.plan(tree, start, goal, p));
  a.resetMap();
  ASSERT_TRUE(a.plan(tree, start, Vector3d(3, 0.6, 1.6), p));
  EXPECT_EQ(layer->builds(), 2u);
  ASSERT_TRUE(b.replan(start, p));
  EXPECT_TRUE(b.lastStats().full_search);
  expectAStarCost(b, true, p, tree, start, goal, "after the other's rebuild");
}

TEST(PlannerSharedLayer, NodeBoundMakesTheNextCallFresh) {
  octomap::OcTree tree(0.2);
  room(tree);
  DStarPlus::Config c = dsConfig();
  c.max_nodes = 50;  // far below one search of this room
  DStarPlus ds(c);
  const Vector3d start(-3, -3, 1), goal(3, -3, 1);
  Path p;
  ASSERT_TRUE(ds.plan(tree, start, goal, p));
  ASSERT_TRUE(ds.replan(Vector3d(-2.6, -3, 1), p));
  EXPECT_TRUE(ds.lastStats().full_search);
  expectAStarCost(ds, true, p, tree, Vector3d(-2.6, -3, 1), goal, "node bound");
}

// The cache has a fixed size and never changes a cost: a one- and a
// two-block cache give every cell the cost and state of the octree read
// directly, before and after edits.
TEST(PlannerSharedLayer, CostCacheIsFixedSizeAndExact) {
  octomap::OcTree tree(0.2);
  room(tree);
  for (int blocks : {1, 2, 2048}) {
    CostMap small(cost(blocks)), fresh(cost(1));
    small.build(tree);
    const std::size_t bytes = small.cacheBytes();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-3.6, 3.2), uz(0.0, 2.0), us(0.2, 1.0);
    for (int round = 0; round < 3; ++round) {
      fresh.build(tree);
      int compared = 0;
      for (int x = -12; x <= 12; ++x)
        for (int y = -12; y <= 12; ++y)
          for (int z = -3; z <= 8; ++z) {
            const CellIndex c{x, y, z};
            // The direct computation: a fresh layer's cost of a cell read
            // once with nothing cached before it (the one-block cache of
            // `fresh` is refilled for every block change).
            ASSERT_EQ(small.cost(c), fresh.cost(c)) << blocks << " blocks, round " << round;
            ASSERT_EQ(small.cachedState(c), small.state(c)) << blocks << " blocks";
            ++compared;
          }
      EXPECT_EQ(compared, 25 * 25 * 12);
      EXPECT_EQ(small.cacheBytes(), bytes);  // fixed, however many cells were read
      std::vector<octomap::OcTreeKey> keys;
      for (int e = 0; e < 3; ++e) {
        const Vector3d lo(u(rng), u(rng), uz(rng));
        fillBox(tree, lo, lo + Vector3d(us(rng), us(rng), us(rng)), e == 0, &keys);
      }
      std::vector<CellIndex> changed;
      small.update(keys, changed);
    }
    if (blocks <= 2) {
      EXPECT_GT(small.cacheFills(), 100u);  // evictions happened
    }
  }
}

TEST(PlannerSharedLayer, BadCacheSizeIsNamed) {
  CostConfig c = cost(3);
  try {
    c.validate();
    FAIL() << "accepted cost_cache_blocks = 3";
  } catch (const PlannerConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.cost_cache_blocks"), std::string::npos) << e.what();
  }
  c.cost_cache_blocks = 0;
  EXPECT_THROW(CostMap m(c), PlannerConfigError);
}

}  // namespace
}  // namespace mcq::planner
