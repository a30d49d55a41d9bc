// D*+ incremental repair against A* from scratch on the same map: random
// map edits (many seeds), start moves, and the work saved by repairing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>

#include "planner/astar.hpp"
#include "planner/dstar_plus.hpp"
#include "test_maps.hpp"

namespace mcq::planner {
namespace {
using Eigen::Vector3d;
using test::fillBox;

CostConfig cost() {
  CostConfig c;
  c.resolution_m = 0.4;
  c.cost_unknown = 5.0;
  c.cost_occupied = 100.0;
  c.risk_radius_vox = 3;
  c.vehicle_radius_m = 0.4;
  c.bound_margin_m = 0.8;
  return c;
}

// 8 x 8 x 2.4 m room, a third of it unknown, a few random boulders.
void randomRoom(octomap::OcTree& t, std::mt19937_64& rng) {
  test::makeShell(t, Vector3d(-4, -4, 0), Vector3d(4, 4, 2.4));
  fillBox(t, Vector3d(-4, -4, 0), Vector3d(4, 1.2, 2.4), false);
  std::uniform_real_distribution<double> u(-3.6, 3.2), us(0.4, 1.2);
  for (int i = 0; i < 4; ++i) {
    const Vector3d lo(u(rng), u(rng), 0.0);
    fillBox(t, lo, lo + Vector3d(us(rng), us(rng), 1.6), true);
  }
}

Vector3d randomFreePoint(CostMap& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-3.8, 3.8), uz(0.2, 2.2);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d p(u(rng), u(rng), uz(rng));
    if (m.state(m.cellOf(p)) == CellState::kFree && m.traversable(m.cellOf(p))) return p;
  }
  return Vector3d(0, -3, 1.2);
}

void expectSameOutcome(DStarPlus& ds, bool ok, const Path& p, AStarPlanner& as, bool ok_a,
                       const Path& pa, const std::string& where) {
  ASSERT_EQ(ok, ok_a) << where << " D*+: " << ds.lastStats().reason
                      << " A*: " << as.lastStats().reason;
  if (!ok) {
    EXPECT_EQ(ds.lastStats().result, as.lastStats().result) << where;
    return;
  }
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost + 1e-9) << where;
}

// The walked D*+ path must cost what g(start) claims.
double walkedCost(CostMap& m, const Path& p, bool start_snapped) {
  double c = 0.0;
  for (std::size_t i = start_snapped ? 1 : 0; i + 1 < p.waypoints_W.size(); ++i) {
    const CellIndex a = m.cellOf(p.waypoints_W[i]), b = m.cellOf(p.waypoints_W[i + 1]);
    c += m.edgeCost(a, m.cost(a), b, m.cost(b));
  }
  return c;
}

TEST(PlannerDStar, SameCostAsAStarAfterRandomEditsManySeeds) {
  int compared = 0, reachable = 0, forward_answers = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    std::mt19937_64 rng(seed);
    octomap::OcTree tree(0.2);
    randomRoom(tree, rng);
    DStarPlus::Config dc;
    dc.cost = cost();
    dc.simplify = false;
    // Odd seeds: always repair (no fresh search for changes near the goal),
    // so the repair code is exercised on every round.
    if (seed % 2 == 1) dc.near_goal_fraction = 0.0;
    // Seeds 3, 6, ...: plain D* Lite loop (no forward search); 5, 10, ...:
    // a forward budget so small that it is mostly exceeded (fallback to the
    // loop after a partial forward search); the rest: the default.
    // Seeds 1, 5, 9, ... keep the default forward_after (512: mostly the
    // plain repair in this room); the others try the forward search after
    // the damage alone (forward_after = 0).
    if (seed % 3 == 0) dc.forward_budget = 0;
    if (seed % 5 == 0) dc.forward_budget = 6;
    if (seed % 4 != 1) dc.forward_after = 0;
    AStarPlanner::Config ac;
    ac.cost = cost();
    ac.simplify = false;
    DStarPlus ds(dc);
    AStarPlanner as(ac);
    CostMap probe(cost());
    probe.build(tree);
    Vector3d start = randomFreePoint(probe, rng);
    const Vector3d goal = randomFreePoint(probe, rng);
    Path p, pa;
    bool ok = ds.plan(tree, start, goal, p);
    bool ok_a = as.plan(tree, start, goal, pa);
    expectSameOutcome(ds, ok, p, as, ok_a, pa, "seed " + std::to_string(seed) + " initial");
    std::uniform_real_distribution<double> u(-3.6, 3.2), uz(0.0, 2.0), us(0.2, 1.2);
    std::uniform_int_distribution<int> kind(0, 2);
    for (int round = 0; round < 6; ++round) {
      // Edits: boulders appear, others vanish (free), unknown gets seen.
      std::vector<octomap::OcTreeKey> keys;
      for (int e = 0; e < 3; ++e) {
        const Vector3d lo(u(rng), u(rng), uz(rng));
        fillBox(tree, lo, lo + Vector3d(us(rng), us(rng), us(rng)), kind(rng) == 0, &keys);
      }
      ds.updateCells(tree, keys);
      // Half the rounds the vehicle also moves a few cells along its path.
      if (ok && round % 2 == 1 && p.waypoints_W.size() > 4) start = p.waypoints_W[3];
      ok = ds.replan(start, p);
      ok_a = as.plan(tree, start, goal, pa);
      const std::string where = "seed " + std::to_string(seed) + " round " + std::to_string(round);
      expectSameOutcome(ds, ok, p, as, ok_a, pa, where);
      if (ok) {
        EXPECT_NEAR(walkedCost(ds.costMap(), p, ds.lastStats().start_snapped), p.cost, 1e-6 * p.cost + 1e-9) << where;
        ++reachable;
      }
      if (ds.lastStats().forward_answered) ++forward_answers;
      if (dc.forward_budget == 0) {
        EXPECT_FALSE(ds.lastStats().forward_answered) << where;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 180);
  EXPECT_GT(reachable, 60);  // the comparison exercised real paths
  EXPECT_GT(forward_answers, 5);  // and answers of the forward search
}

// Random blocks appearing just ahead of the vehicle, on its path (the worst
// case of a backward search, where the forward search answers), in a
// corridor with random rubble; the vehicle moves on along its path, so the
// backward state the forward answers leave unrepaired is used again.
TEST(PlannerDStar, RandomBlocksBesideTheStartSameCostAsAStar) {
  int compared = 0, forward_answers = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    octomap::OcTree tree(0.2);
    test::makeRoom(tree, Vector3d(-8, -2.8, 0), Vector3d(8, 2.8, 2.4));
    std::uniform_real_distribution<double> ux(-5, 6), uy(-2.8, 2.0), us(0.4, 1.2), uj(-0.6, 0.6);
    for (int i = 0; i < 5; ++i) {
      const Vector3d lo(ux(rng), uy(rng), 0.0);
      fillBox(tree, lo, lo + Vector3d(us(rng), us(rng), 1.2 + us(rng)), true);
    }
    DStarPlus::Config dc;
    dc.cost = cost();
    dc.simplify = false;
    dc.forward_after = seed % 4 == 0 ? 64 : 0;  // these repairs are small: try it early
    AStarPlanner::Config ac;
    ac.cost = cost();
    ac.simplify = false;
    DStarPlus ds(dc);
    AStarPlanner as(ac);
    Vector3d start(-7.2, 0, 1.2);
    const Vector3d goal(7.2, 0, 1.2);
    Path p, pa;
    bool ok = ds.plan(tree, start, goal, p);
    ASSERT_EQ(ok, as.plan(tree, start, goal, pa)) << "seed " << seed;
    for (int round = 0; ok && round < 5; ++round) {
      // A block on the path 1.2-2 m ahead, across about half the corridor.
      const std::size_t k = std::min<std::size_t>(4, p.waypoints_W.size() - 1);
      const Vector3d c = p.waypoints_W[k] + Vector3d(uj(rng), uj(rng), uj(rng));
      std::vector<octomap::OcTreeKey> keys;
      fillBox(tree, c - Vector3d(0.4, 0.8, 0.6), c + Vector3d(0.4, 0.8, 0.6), true, &keys);
      ds.updateCells(tree, keys);
      if (p.waypoints_W.size() > 2) start = p.waypoints_W[1];  // one cell on
      ok = ds.replan(start, p);
      const bool ok_a = as.plan(tree, start, goal, pa);
      const std::string where = "seed " + std::to_string(seed) + " round " + std::to_string(round);
      expectSameOutcome(ds, ok, p, as, ok_a, pa, where);
      if (ok) {
        EXPECT_NEAR(walkedCost(ds.costMap(), p, ds.lastStats().start_snapped), p.cost,
                    1e-6 * p.cost + 1e-9) << where;
      }
      if (ds.lastStats().forward_answered) ++forward_answers;
      ++compared;
    }
  }
  std::printf("compared %d, forward answers %d\n", compared, forward_answers);
  EXPECT_GT(compared, 60);
  EXPECT_GT(2 * forward_answers, compared);  // mostly answered by the forward search
}

// The worst case of a backward search (bench_dstar case 1): a block appears
// just ahead of the vehicle and the path must go round it beside the start.
// g(start) rises, and the D* Lite loop would settle every cell keyed below
// the new g(start) down the whole corridor; the forward search from the
// start meets the backward values the change did not touch. Both give A*'s
// cost; the vehicle then moves on round the block (the backward state is
// still unrepaired) and a second change moves the gap to the other side:
// each answer must be A*'s, not the stale g of the straight path.
TEST(PlannerDStar, DetourBesideTheStartIsRepairedFromTheStartSide) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Vector3d(-10, -2.8, 0), Vector3d(10, 2.8, 2.4));
  DStarPlus::Config dc;
  dc.cost = cost();
  dc.simplify = false;
  dc.forward_after = 0;  // a small map: the plain repair would need fewer than the default
  DStarPlus::Config plain_cfg = dc;
  plain_cfg.forward_budget = 0;
  DStarPlus ds(dc), plain(plain_cfg);
  AStarPlanner::Config ac;
  ac.cost = cost();
  ac.simplify = false;
  AStarPlanner as(ac);
  const Vector3d goal(8.5, 0, 1.2);
  Vector3d start(-8, 0, 1.2);
  Path p, pp, pa;
  ASSERT_TRUE(ds.plan(tree, start, goal, p));
  ASSERT_TRUE(plain.plan(tree, start, goal, pp));
  const double straight = p.cost;
  // A block 1.6 m ahead over most of the width: the gap is at y > 1.2 m.
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(-6.4, -2.8, 0), Vector3d(-5.6, 1.2, 2.4), true, &keys);
  ds.updateCells(tree, keys);
  plain.updateCells(tree, keys);
  start = Vector3d(-7.6, 0, 1.2);
  ASSERT_TRUE(ds.replan(start, p)) << ds.lastStats().reason;
  ASSERT_TRUE(plain.replan(start, pp)) << plain.lastStats().reason;
  ASSERT_TRUE(as.plan(tree, start, goal, pa));
  EXPECT_TRUE(ds.lastStats().forward_answered);
  EXPECT_FALSE(ds.lastStats().full_search);
  EXPECT_FALSE(plain.lastStats().forward_answered);
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
  EXPECT_NEAR(pp.cost, pa.cost, 1e-9 * pa.cost);
  EXPECT_GT(p.cost, straight - 0.4 + 0.5);  // the detour costs more than the 0.4 m saved
  EXPECT_NEAR(walkedCost(ds.costMap(), p, ds.lastStats().start_snapped), p.cost, 1e-6 * p.cost);
  // Far fewer expansions than the loop: it settles the corridor to the goal.
  EXPECT_LT(3 * ds.lastStats().expanded, plain.lastStats().expanded)
      << ds.lastStats().expanded << " vs " << plain.lastStats().expanded;
  bool through_gap = false;
  for (const Vector3d& w : p.waypoints_W)
    if (w.x() > -6.4 && w.x() < -5.6) through_gap = through_gap || w.y() > 1.2;
  EXPECT_TRUE(through_gap);
  // Moving on towards the gap, then the gap closes and one opens at y < -1.2.
  const Vector3d steps[] = {Vector3d(-7.2, 0.4, 1.2), Vector3d(-6.8, 1.2, 1.2)};
  for (const Vector3d& at : steps) {
    start = at;
    ASSERT_TRUE(ds.replan(start, p)) << ds.lastStats().reason;
    ASSERT_TRUE(as.plan(tree, start, goal, pa));
    EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost) << at.transpose();
  }
  keys.clear();
  fillBox(tree, Vector3d(-6.4, 1.2, 0), Vector3d(-5.6, 2.8, 2.4), true, &keys);
  fillBox(tree, Vector3d(-6.4, -2.8, 0), Vector3d(-5.6, -1.2, 2.4), false, &keys);
  ds.updateCells(tree, keys);
  plain.updateCells(tree, keys);
  ASSERT_TRUE(ds.replan(start, p)) << ds.lastStats().reason;
  ASSERT_TRUE(plain.replan(start, pp)) << plain.lastStats().reason;
  ASSERT_TRUE(as.plan(tree, start, goal, pa));
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
  EXPECT_NEAR(pp.cost, pa.cost, 1e-9 * pa.cost);
  EXPECT_NEAR(walkedCost(ds.costMap(), p, ds.lastStats().start_snapped), p.cost, 1e-6 * p.cost);
  bool through_new_gap = false;
  for (const Vector3d& w : p.waypoints_W)
    if (w.x() > -6.4 && w.x() < -5.6) through_new_gap = through_new_gap || w.y() < -1.2;
  EXPECT_TRUE(through_new_gap);
  // The whole way closed: unreachable, as for A*.
  keys.clear();
  fillBox(tree, Vector3d(-6.4, -2.8, 0), Vector3d(-5.6, -1.2, 2.4), true, &keys);
  ds.updateCells(tree, keys);
  EXPECT_FALSE(ds.replan(start, p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kUnreachable) << ds.lastStats().reason;
  EXPECT_FALSE(as.plan(tree, start, goal, pa));
}

// A forward budget too small for the detour: the forward search gives up
// and the D* Lite loop finishes the repair (same cost, not answered forward).
TEST(PlannerDStar, ForwardSearchOverBudgetFallsBackToTheLoop) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Vector3d(-10, -2.8, 0), Vector3d(10, 2.8, 2.4));
  DStarPlus::Config dc;
  dc.cost = cost();
  dc.forward_budget = 3;
  dc.forward_after = 0;
  DStarPlus ds(dc);
  AStarPlanner::Config ac;
  ac.cost = cost();
  AStarPlanner as(ac);
  const Vector3d goal(8.5, 0, 1.2), start(-7.6, 0, 1.2);
  Path p, pa;
  ASSERT_TRUE(ds.plan(tree, Vector3d(-8, 0, 1.2), goal, p));
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(-6.4, -2.8, 0), Vector3d(-5.6, 1.2, 2.4), true, &keys);
  ds.updateCells(tree, keys);
  ASSERT_TRUE(ds.replan(start, p)) << ds.lastStats().reason;
  EXPECT_FALSE(ds.lastStats().forward_answered);
  EXPECT_EQ(ds.lastStats().forward_expanded, 4u);  // the budget and the one that exceeded it
  EXPECT_GT(ds.lastStats().expanded, 100u);
  ASSERT_TRUE(as.plan(tree, start, goal, pa));
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
}

TEST(PlannerDStar, ReplanAfterMovingTheStartIsIncremental) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Vector3d(-10, -3, 0), Vector3d(10, 3, 2.4));
  fillBox(tree, Vector3d(-2, -3, 0), Vector3d(-1.2, 1.2, 2.4), true);  // a rib
  DStarPlus::Config dc;
  dc.cost = cost();
  DStarPlus ds(dc);
  AStarPlanner::Config ac;
  ac.cost = cost();
  AStarPlanner as(ac);
  const Vector3d goal(8, 0, 1.2);
  Path p, pa;
  ASSERT_TRUE(ds.plan(tree, Vector3d(-8, 0, 1.2), goal, p));
  const std::size_t initial = ds.lastStats().expanded;
  EXPECT_TRUE(ds.lastStats().full_search);
  // Move 1.6 m towards the goal.
  const Vector3d moved(-6.4, 0.2, 1.2);
  ASSERT_TRUE(ds.replan(moved, p)) << ds.lastStats().reason;
  EXPECT_FALSE(ds.lastStats().full_search);
  EXPECT_LT(ds.lastStats().expanded, initial / 4);
  ASSERT_TRUE(as.plan(tree, moved, goal, pa));
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
  EXPECT_EQ(p.waypoints_W.front(), moved);
  // A new wall next to the vehicle: repaired, still optimal, cheaper than a new search.
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(-5.2, -1.2, 0), Vector3d(-4.4, 3, 2.4), true, &keys);
  ds.updateCells(tree, keys);
  EXPECT_GT(ds.lastStats().cells_changed, 0u);
  ASSERT_TRUE(ds.replan(moved, p)) << ds.lastStats().reason;
  const std::size_t repair = ds.lastStats().expanded;
  ASSERT_TRUE(as.plan(tree, moved, goal, pa));
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
  DStarPlus fresh(dc);
  Path pf;
  ASSERT_TRUE(fresh.plan(tree, moved, goal, pf));
  EXPECT_LT(repair, fresh.lastStats().expanded);
  EXPECT_NEAR(pf.cost, p.cost, 1e-9 * p.cost);
}

TEST(PlannerDStar, GoalCellBecomingBlockedMovesOrInvalidatesTheGoal) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Vector3d(-4, -3, 0), Vector3d(4, 3, 2.4));
  DStarPlus::Config dc;
  dc.cost = cost();
  DStarPlus ds(dc);
  Path p;
  ASSERT_TRUE(ds.plan(tree, Vector3d(-3, 0, 1.2), Vector3d(3, 0, 1.2), p));
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(2.8, -0.4, 0.8), Vector3d(3.6, 0.4, 1.6), true, &keys);
  ds.updateCells(tree, keys);
  // Within the snap radius (1 m) there is still free space: a new goal cell.
  ASSERT_TRUE(ds.replan(Vector3d(-3, 0, 1.2), p)) << ds.lastStats().reason;
  EXPECT_TRUE(ds.lastStats().goal_snapped);
  EXPECT_TRUE(ds.lastStats().full_search);
  EXPECT_GT((p.waypoints_W.back() - Vector3d(3, 0, 1.2)).norm(), 0.5);
  // Fill the whole neighbourhood: no goal cell left.
  keys.clear();
  fillBox(tree, Vector3d(1.6, -2, 0), Vector3d(4, 2, 2.4), true, &keys);
  ds.updateCells(tree, keys);
  EXPECT_FALSE(ds.replan(Vector3d(-3, 0, 1.2), p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kGoalInvalid);
}

TEST(PlannerDStar, GrowingMapIsRepairedAndStaysOptimal) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Vector3d(-4, -3, 0), Vector3d(4, 3, 2.4));
  DStarPlus::Config dc;
  dc.cost = cost();
  DStarPlus ds(dc);
  AStarPlanner::Config ac;
  ac.cost = cost();
  AStarPlanner as(ac);
  Path p, pa;
  ASSERT_TRUE(ds.plan(tree, Vector3d(-3, 0, 1.2), Vector3d(3, 0, 1.2), p));
  // The map grows well beyond the old bound (a new free region outside).
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(8, -2, 0), Vector3d(10, 2, 2), false, &keys);
  ds.updateCells(tree, keys);
  ASSERT_TRUE(ds.replan(Vector3d(-3, 0, 1.2), p));
  EXPECT_FALSE(ds.lastStats().full_search);  // a bound growth is repaired
  ASSERT_TRUE(as.plan(tree, Vector3d(-3, 0, 1.2), Vector3d(3, 0, 1.2), pa));
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
}

// A bound growth opens edges between the search tree and cells that were
// outside the bound (unknown, now traversable at C_u) and that no scan
// reported. Here the only way from the goal to the moved start runs through
// them: the repair must re-evaluate them to find A*'s path.
TEST(PlannerDStar, BoundGrowthOpensUnreportedCellsToTheRepair) {
  octomap::OcTree tree(0.2);
  fillBox(tree, Vector3d(-4, -3, 0), Vector3d(4, 3, 2.4), false);  // free, unknown around
  // A sealed pocket inside it holds the first start: the backward search from
  // the goal floods all it can reach, out to the bound, and finds no path.
  test::makeRoom(tree, Vector3d(-3.2, -0.8, 0.4), Vector3d(-1.6, 0.8, 2.0));
  DStarPlus::Config dc;
  dc.cost = cost();
  DStarPlus ds(dc);
  AStarPlanner::Config ac;
  ac.cost = cost();
  AStarPlanner as(ac);
  Path p, pa;
  const Vector3d goal(3, 0, 1.2), pocket(-2.4, 0, 1.2);
  EXPECT_FALSE(ds.plan(tree, pocket, goal, p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kUnreachable) << ds.lastStats().reason;
  EXPECT_FALSE(as.plan(tree, pocket, goal, pa));
  // Free space seen 6 m beyond the bound (x <= 4.8 m); the vehicle is there.
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Vector3d(10, -1, 0.4), Vector3d(12, 1, 2.0), false, &keys);
  ds.updateCells(tree, keys);
  const Vector3d there(11, 0, 1.2);
  ASSERT_TRUE(ds.replan(there, p)) << ds.lastStats().reason;
  EXPECT_FALSE(ds.lastStats().full_search);
  ASSERT_TRUE(as.plan(tree, there, goal, pa)) << as.lastStats().reason;
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
  EXPECT_GT(p.cost, 5.0 * 5.0);  // >= 5 m of unknown space at C_u = 5
}

}  // namespace
}  // namespace mcq::planner

namespace mcq::planner {
namespace {
// Map changes that were never reported (updateCells() skipped) but grew the
// tree are detected from the node count: the layer is rebuilt, not reused stale.
TEST(PlannerDStar, UnreportedMapGrowthTriggersARebuild) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Eigen::Vector3d(-4, -3, 0), Eigen::Vector3d(4, 3, 2.4));
  DStarPlus::Config dc;
  dc.cost = cost();
  DStarPlus ds(dc);
  AStarPlanner::Config ac;
  ac.cost = cost();
  AStarPlanner as(ac);
  Path p, pa;
  const Eigen::Vector3d s(-3, 0, 1.2), g(3, 0, 1.2);
  ASSERT_TRUE(ds.plan(tree, s, g, p));
  // A wall across the room (a gap at y in [1.2, 2.8) is left), not reported.
  // (The 0.4 m cell holding y = 2.8..3.2 reads occupied: it contains shell voxels.)
  const std::size_t size_before = tree.size();
  test::fillBox(tree, Eigen::Vector3d(0, -3, 0), Eigen::Vector3d(0.4, 1.2, 2.4), true);
  ASSERT_NE(tree.size(), size_before);  // the edit expanded pruned nodes
  ASSERT_TRUE(ds.replan(s, p)) << ds.lastStats().reason;
  EXPECT_TRUE(ds.lastStats().full_search);
  ASSERT_TRUE(as.plan(tree, s, g, pa)) << as.lastStats().reason;
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
  EXPECT_GT(p.cost, 6.0 + 0.5);
}
}  // namespace
}  // namespace mcq::planner

namespace mcq::planner {
namespace {
// A change that raises costs close to the goal makes the next replan a fresh
// search (cheaper than repairing most of the backward tree); with the rule
// off it is repaired. Both give A*'s cost.
TEST(PlannerDStar, ChangeNearTheGoalSearchesAfresh) {
  for (const double fraction : {0.5, 0.0}) {
    octomap::OcTree tree(0.2);
    test::makeRoom(tree, Eigen::Vector3d(-10, -2.8, 0), Eigen::Vector3d(10, 2.8, 2.4));
    DStarPlus::Config dc;
    dc.cost = cost();
    dc.near_goal_fraction = fraction;
    DStarPlus ds(dc);
    AStarPlanner::Config ac;
    ac.cost = cost();
    AStarPlanner as(ac);
    Path p, pa;
    const Eigen::Vector3d s(-8, 0, 1.2), g(8, 0, 1.2);
    ASSERT_TRUE(ds.plan(tree, s, g, p));
    std::vector<octomap::OcTreeKey> keys;  // a block on the axis 2 m before the goal
    test::fillBox(tree, Eigen::Vector3d(5.6, -0.8, 0), Eigen::Vector3d(6.4, 0.8, 2.4), true, &keys);
    ds.updateCells(tree, keys);
    EXPECT_EQ(ds.lastStats().change_near_goal, fraction > 0.0);
    ASSERT_TRUE(ds.replan(s, p));
    EXPECT_EQ(ds.lastStats().full_search, fraction > 0.0);
    ASSERT_TRUE(as.plan(tree, s, g, pa));
    EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost) << "fraction " << fraction;
  }
}
// Cells a scan changes far from the search touch no vertex: no node is made
// for them and nothing is re-evaluated (the flight case: most changed cells
// of a scan lie at the frontier, away from both searches).
TEST(PlannerDStar, ChangesFarFromTheSearchTouchNoVertex) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Eigen::Vector3d(-10, -2.8, 0), Eigen::Vector3d(10, 2.8, 2.4));
  DStarPlus::Config dc;
  dc.cost = cost();
  DStarPlus ds(dc);
  Path p;
  const Eigen::Vector3d s(-8, 0, 1.2), g(-5, 0, 1.2);
  ASSERT_TRUE(ds.plan(tree, s, g, p));
  const double cost_before = p.cost;
  const std::size_t nodes = ds.nodeCount();
  std::vector<octomap::OcTreeKey> keys;  // a boulder 10 m east of the search
  test::fillBox(tree, Eigen::Vector3d(5, -0.8, 0.4), Eigen::Vector3d(6.2, 0.8, 2.0), true, &keys);
  ds.updateCells(tree, keys);
  EXPECT_GT(ds.lastStats().cells_changed, 100u);
  EXPECT_EQ(ds.lastStats().vertex_updates, 0u);
  EXPECT_EQ(ds.nodeCount(), nodes);
  ASSERT_TRUE(ds.replan(s, p));
  EXPECT_FALSE(ds.lastStats().full_search);
  EXPECT_EQ(ds.lastStats().expanded, 0u);
  EXPECT_EQ(p.cost, cost_before);
}

// A hole opens in a wall that closed the way (its cells were blocked and
// had no vertex). The repair must evaluate each opened cell itself even when
// the changed-cell list names it only after a neighbour of it that the
// search had settled (the order CostMap::update gives is not promised).
TEST(PlannerDStar, OpenedCellsAreEvaluatedWhateverTheOrderOfTheChangedCells) {
  octomap::OcTree tree(0.2);
  test::makeRoom(tree, Eigen::Vector3d(-6, -2.8, 0), Eigen::Vector3d(6, 2.8, 2.4));
  fillBox(tree, Eigen::Vector3d(-0.4, -2.8, 0), Eigen::Vector3d(0.4, 2.8, 2.4), true);
  // No risk layer: the settled cells next to the hole keep their cost, so
  // no re-expansion of theirs would find the opened cells by chance.
  CostConfig cc = cost();
  cc.risk_radius_vox = 0;
  auto layer = std::make_shared<CostMap>(cc);
  DStarPlus::Config dc;
  dc.cost = cc;
  DStarPlus ds(dc, layer);
  Path p, pa;
  const Eigen::Vector3d s(-4, 0, 1.2), g(4, 0, 1.2);
  EXPECT_FALSE(ds.plan(tree, s, g, p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kUnreachable);
  const CostMap before = *layer;
  std::vector<octomap::OcTreeKey> keys;
  fillBox(tree, Eigen::Vector3d(-0.4, -1.2, 0.4), Eigen::Vector3d(0.4, 1.2, 2.0), false, &keys);
  std::vector<CellIndex> cells;
  layer->update(keys, cells);
  // Cells that were traversable (those settled on the goal side) first,
  // the opened ones after them. The list may name more cells than changed
  // (CostMap::update's contract: cells whose cost *may* have changed), so
  // every traversable cell around the hole is named before the hole.
  CostMap old_costs = before;
  std::vector<CellIndex> order;
  for (int x = -6; x <= 5; ++x)
    for (int y = -5; y <= 4; ++y)
      for (int z = 0; z <= 5; ++z)
        if (old_costs.cost({x, y, z}) < CostMap::kInf) order.push_back({x, y, z});
  std::size_t opened = 0;
  for (const CellIndex& c : cells) {
    if (old_costs.cost(c) < CostMap::kInf) {
      order.insert(order.begin(), c);
    } else {
      order.push_back(c);
      if (layer->cost(c) < CostMap::kInf) ++opened;
    }
  }
  ASSERT_GT(opened, 0u);
  ds.costsChanged(order);
  ASSERT_TRUE(ds.replan(s, p)) << ds.lastStats().reason;
  EXPECT_FALSE(ds.lastStats().full_search);
  AStarPlanner::Config ac;
  ac.cost = cc;
  AStarPlanner as(ac);
  ASSERT_TRUE(as.plan(tree, s, g, pa));
  EXPECT_NEAR(p.cost, pa.cost, 1e-9 * pa.cost);
}
}  // namespace
}  // namespace mcq::planner
