// Path shape on hand-built maps: obstacles, unknown space, the risk layer,
// narrow passages, snapping and failure reasons. Run on both planners.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "planner/astar.hpp"
#include "planner/dstar_plus.hpp"
#include "test_maps.hpp"

namespace mcq::planner {
namespace {
using Eigen::Vector3d;
using test::fillBox;
using test::makeRoom;

CostConfig baseCost() {
  CostConfig c;
  c.resolution_m = 0.4;
  c.cost_unknown = 5.0;
  c.cost_occupied = 100.0;
  c.risk_radius_vox = 0;
  c.vehicle_radius_m = 0.4;
  c.bound_margin_m = 1.0;
  return c;
}

DStarPlus::Config dsConfig(const CostConfig& c, bool simplify = false) {
  DStarPlus::Config d;
  d.cost = c;
  d.simplify = simplify;
  return d;
}

AStarPlanner::Config asConfig(const CostConfig& c) {
  AStarPlanner::Config a;
  a.cost = c;
  a.simplify = false;
  return a;
}

// Raw grid path as cells (simplify off: waypoints are cell centres).
std::vector<CellIndex> cellsOf(const CostMap& m, const Path& p) {
  std::vector<CellIndex> out;
  for (const auto& w : p.waypoints_W) out.push_back(m.cellOf(w));
  return out;
}

// Room 12 x 8 x 2.4 m with a wall at x = [0, 0.4) and a gap at y in [gap_lo, gap_hi).
void roomWithWall(octomap::OcTree& t, double gap_lo, double gap_hi) {
  makeRoom(t, Vector3d(-6, -4, 0), Vector3d(6, 4, 2.4));
  fillBox(t, Vector3d(0, -4, 0), Vector3d(0.4, gap_lo, 2.4), true);
  fillBox(t, Vector3d(0, gap_hi, 0), Vector3d(0.4, 4, 2.4), true);
}

TEST(PlannerPaths, AvoidsOccupiedCellsAndUsesTheGap) {
  octomap::OcTree tree(0.2);
  roomWithWall(tree, 2.0, 4.0);
  DStarPlus ds(dsConfig(baseCost(), true));
  Path p;
  const Vector3d s(-4, -2, 1.2), g(4, -2, 1.2);
  ASSERT_TRUE(ds.plan(tree, s, g, p)) << ds.lastStats().reason;
  EXPECT_EQ(p.waypoints_W.front(), s);
  EXPECT_EQ(p.waypoints_W.back(), g);
  // Densely sample the (shortcut) polyline: never in an occupied or blocked cell.
  CostMap& m = ds.costMap();
  bool through_gap = false;
  for (std::size_t i = 0; i + 1 < p.waypoints_W.size(); ++i) {
    const Vector3d a = p.waypoints_W[i], b = p.waypoints_W[i + 1];
    for (int k = 0; k <= 100; ++k) {
      const Vector3d q = a + (b - a) * (k / 100.0);
      const CellIndex c = m.cellOf(q);
      ASSERT_NE(m.state(c), CellState::kOccupied) << q.transpose();
      ASSERT_TRUE(m.traversable(c)) << q.transpose();
      if (q.x() >= 0.0 && q.x() < 0.4) through_gap = through_gap || q.y() > 2.0;
    }
  }
  EXPECT_TRUE(through_gap);
  // The direct line is 8 m; the detour through the gap must be longer.
  EXPECT_GT(p.cost, 8.0 + 1.0);
  // Simplification leaves few waypoints in an open room.
  EXPECT_LE(p.waypoints_W.size(), 6u);
}

TEST(PlannerPaths, PrefersFreeOverUnknown) {
  // Room whose middle band x in [-1.2, 1.2), y in [-4, 2.4) was never seen
  // (unknown); a known-free corridor at y in [2.4, 4) goes around it.
  octomap::OcTree t2(0.2);
  test::makeShell(t2, Vector3d(-6, -4, 0), Vector3d(6, 4, 2.4));
  fillBox(t2, Vector3d(-6, -4, 0), Vector3d(-1.2, 4, 2.4), false);
  fillBox(t2, Vector3d(1.2, -4, 0), Vector3d(6, 4, 2.4), false);
  fillBox(t2, Vector3d(-1.2, 2.4, 0), Vector3d(1.2, 4, 2.4), false);
  const Vector3d s(-4, -2, 1.2), g(4, -2, 1.2);
  CostConfig c = baseCost();
  {
    DStarPlus ds(dsConfig(c));
    Path p;
    ASSERT_TRUE(ds.plan(t2, s, g, p)) << ds.lastStats().reason;
    for (const CellIndex& ci : cellsOf(ds.costMap(), p))
      EXPECT_EQ(ds.costMap().state(ci), CellState::kFree);
  }
  {
    c.cost_unknown = 1.0;  // unknown as cheap as free: the straight line wins
    DStarPlus ds(dsConfig(c));
    Path p;
    ASSERT_TRUE(ds.plan(t2, s, g, p)) << ds.lastStats().reason;
    int unknown = 0;
    for (const CellIndex& ci : cellsOf(ds.costMap(), p))
      unknown += ds.costMap().state(ci) == CellState::kUnknown;
    EXPECT_GT(unknown, 3);
    EXPECT_NEAR(p.cost, 8.0, 0.01);
  }
}

// Distance in cells from a cell to the nearest occupied cell (brute force).
double wallDistance(CostMap& m, const CellIndex& c) {
  const int d2 = m.distanceSq(c);
  return d2 < 0 ? 99.0 : std::sqrt(double(d2));
}

TEST(PlannerPaths, RiskLayerPushesThePathAwayFromWalls) {
  // Room 16 x 8 x 4 m; start and goal 3 cells (1.2 m) from the y = -4 wall.
  octomap::OcTree tree(0.2);
  makeRoom(tree, Vector3d(-8, -4, 0), Vector3d(8, 4, 4));
  const Vector3d s(-6, -2.9, 1.8), g(6, -2.9, 1.8);
  CostConfig c = baseCost();
  c.risk_radius_vox = 0;
  {
    DStarPlus ds(dsConfig(c));
    Path p;
    ASSERT_TRUE(ds.plan(tree, s, g, p));
    EXPECT_NEAR(p.cost, 12.0, 1e-6);  // no risk: the straight line along the wall
  }
  c.risk_radius_vox = 4;
  DStarPlus ds(dsConfig(c));
  Path p;
  ASSERT_TRUE(ds.plan(tree, s, g, p));
  const auto cells = cellsOf(ds.costMap(), p);
  // Away from the endpoints the path leaves the risk band (d >= r = 4 cells).
  int risky_middle = 0;
  for (const CellIndex& ci : cells) {
    const Vector3d w = ds.costMap().centreOf(ci);
    if (std::fabs(w.x()) < 4.0) risky_middle += wallDistance(ds.costMap(), ci) < 4.0;
  }
  EXPECT_EQ(risky_middle, 0);
  // Still cheaper than following the wall inside the risk band.
  EXPECT_LT(p.cost, 12.0 * (1.0 + 5.0 / 4.0));
  // A* on the same cost model agrees on the optimum.
  AStarPlanner as(asConfig(c));
  Path pa;
  ASSERT_TRUE(as.plan(tree, s, g, pa));
  EXPECT_NEAR(pa.cost, p.cost, 1e-6 * p.cost);
}

TEST(PlannerPaths, EntersRiskOnlyWhenThereIsNoOtherWay) {
  // Two rooms joined by a 2.0 m wide corridor: every corridor cell is within
  // r = 4 cells of a wall, yet it is the only way.
  octomap::OcTree tree(0.2);
  fillBox(tree, Vector3d(-8.4, -4.4, -0.4), Vector3d(8.4, 4.4, 4.4), true);
  fillBox(tree, Vector3d(-8, -4, 0), Vector3d(-2, 4, 4), false);
  fillBox(tree, Vector3d(2, -4, 0), Vector3d(8, 4, 4), false);
  fillBox(tree, Vector3d(-2, -1.2, 1.2), Vector3d(2, 0.8, 3.2), false);
  CostConfig c = baseCost();
  c.risk_radius_vox = 4;
  DStarPlus ds(dsConfig(c));
  Path p;
  ASSERT_TRUE(ds.plan(tree, Vector3d(-5, 0, 2), Vector3d(5, 0, 2), p)) << ds.lastStats().reason;
  int risky_corridor = 0;
  for (const CellIndex& ci : cellsOf(ds.costMap(), p)) {
    const Vector3d w = ds.costMap().centreOf(ci);
    if (std::fabs(w.x()) < 1.6) {
      EXPECT_LT(wallDistance(ds.costMap(), ci), 4.0);
      ++risky_corridor;
    }
  }
  EXPECT_GE(risky_corridor, 8);
  EXPECT_GT(p.cost, 10.0);  // paid the risk
}

TEST(PlannerPaths, PassageNarrowerThanTheVehicleIsImpassable) {
  CostConfig c = baseCost();
  c.vehicle_radius_m = 0.6;  // needs a free width >= 1.2 m
  const Vector3d s(-4, -2, 1.2), g(4, -2, 1.2);
  for (const double width : {0.8, 1.2, 2.0}) {
    octomap::OcTree tree(0.2);
    roomWithWall(tree, 2.0, 2.0 + width);
    DStarPlus ds(dsConfig(c));
    AStarPlanner as(asConfig(c));
    Path p, pa;
    const bool ok = ds.plan(tree, s, g, p);
    const bool ok_a = as.plan(tree, s, g, pa);
    EXPECT_EQ(ok, ok_a) << "width " << width;
    if (width < 1.2) {
      EXPECT_FALSE(ok) << "width " << width;
      EXPECT_EQ(ds.lastStats().result, PlanResult::kUnreachable);
      EXPECT_EQ(as.lastStats().result, PlanResult::kUnreachable);
      EXPECT_FALSE(ds.lastStats().reason.empty());
    } else {
      EXPECT_TRUE(ok) << "width " << width << ": " << ds.lastStats().reason;
      EXPECT_NEAR(p.cost, pa.cost, 1e-6 * pa.cost);
    }
  }
}

TEST(PlannerPaths, SnapsOrFailsWithAReason) {
  octomap::OcTree tree(0.2);
  roomWithWall(tree, 2.0, 4.0);
  CostConfig c = baseCost();
  DStarPlus::Config dc = dsConfig(c);
  dc.snap_radius_m = 1.0;
  DStarPlus ds(dc);
  Path p;
  // Start inside the wall at x = 0.2: the nearest free traversable cell is
  // within 1 m.
  ASSERT_TRUE(ds.plan(tree, Vector3d(0.2, -2, 1.2), Vector3d(4, -2, 1.2), p))
      << ds.lastStats().reason;
  EXPECT_TRUE(ds.lastStats().start_snapped);
  EXPECT_EQ(p.waypoints_W.front(), Vector3d(0.2, -2, 1.2));
  // Goal far outside the map (unknown, out of bound): no cell to snap to.
  EXPECT_FALSE(ds.plan(tree, Vector3d(-4, -2, 1.2), Vector3d(40, 0, 1), p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kGoalInvalid);
  EXPECT_FALSE(ds.hasGoal());
  EXPECT_FALSE(ds.replan(Vector3d(-4, -2, 1.2), p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kNoGoal);
  // Non-finite or absurd inputs are refused with a reason, not converted.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ds.plan(tree, Vector3d(-4, -2, 1.2), Vector3d(nan, 0, 1), p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kGoalInvalid);
  EXPECT_FALSE(ds.plan(tree, Vector3d(1e12, -2, 1.2), Vector3d(4, -2, 1.2), p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kStartInvalid);
  AStarPlanner as0(asConfig(c));
  EXPECT_FALSE(as0.plan(tree, Vector3d(-4, nan, 1.2), Vector3d(4, -2, 1.2), p));
  EXPECT_EQ(as0.lastStats().result, PlanResult::kStartInvalid);
  // Goal outside the closed room but inside the bound: known-free pocket
  // sealed off by the shell.
  fillBox(tree, Vector3d(6.4, -4, 0), Vector3d(7.2, -3.2, 0.8), false);
  DStarPlus ds2(dc);
  EXPECT_FALSE(ds2.plan(tree, Vector3d(-4, -2, 1.2), Vector3d(6.8, -3.6, 0.4), p));
  EXPECT_EQ(ds2.lastStats().result, PlanResult::kUnreachable);
  AStarPlanner as(asConfig(c));
  EXPECT_FALSE(as.plan(tree, Vector3d(-4, -2, 1.2), Vector3d(6.8, -3.6, 0.4), p));
  EXPECT_EQ(as.lastStats().result, PlanResult::kUnreachable);
}

TEST(PlannerPaths, ExpansionCapIsReportedAndTheSearchResumes) {
  octomap::OcTree tree(0.2);
  roomWithWall(tree, 2.0, 4.0);
  DStarPlus::Config dc = dsConfig(baseCost());
  dc.max_expansions = 50;
  DStarPlus ds(dc);
  Path p;
  EXPECT_FALSE(ds.plan(tree, Vector3d(-4, -2, 1.2), Vector3d(4, -2, 1.2), p));
  EXPECT_EQ(ds.lastStats().result, PlanResult::kExpansionCap);
  EXPECT_EQ(ds.lastStats().expanded, 50u);
  // Each replan continues the same search: it eventually completes.
  bool ok = false;
  for (int i = 0; i < 1000 && !ok; ++i) ok = ds.replan(Vector3d(-4, -2, 1.2), p);
  ASSERT_TRUE(ok);
  AStarPlanner as(asConfig(baseCost()));
  Path pa;
  ASSERT_TRUE(as.plan(tree, Vector3d(-4, -2, 1.2), Vector3d(4, -2, 1.2), pa));
  EXPECT_NEAR(p.cost, pa.cost, 1e-6 * pa.cost);
  AStarPlanner::Config ac = asConfig(baseCost());
  ac.max_expansions = 50;
  AStarPlanner capped(ac);
  EXPECT_FALSE(capped.plan(tree, Vector3d(-4, -2, 1.2), Vector3d(4, -2, 1.2), pa));
  EXPECT_EQ(capped.lastStats().result, PlanResult::kExpansionCap);
}

}  // namespace
}  // namespace mcq::planner
