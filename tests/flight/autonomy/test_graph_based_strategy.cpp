// The graph-based strategy in the pipeline's services (hand-built maps, the
// D*+ cost layer's clearance), and the plan's strategy field.
#include <gtest/gtest.h>

#include "autonomy/graph_based_strategy.hpp"
#include "mission/validate.hpp"
#include "strategy_harness.hpp"

namespace mcq::autonomy {
namespace {

using testing::buildWorld;
using testing::Harness;
using testing::smallMapConfig;

GraphBasedConfig smallGraph() {
  GraphBasedConfig g;
  g.planner.local.box_half_m = {8, 3, 2};
  g.planner.local.num_vertices_max = 150;
  g.planner.gain.range_m = 10.0;
  return g;
}

TEST(GraphBased, FliesTowardsTheUnknownWithinTheTraverseLength) {
  Harness h(smallMapConfig());
  // Corridor x in [-4, 9) m, 4 m wide, open at +x.
  buildWorld(h.map(), {{-20, 44, -10, 9, 0, 15}}, {{45, 45, -10, 9, 0, 15}});
  GraphBasedStrategy gb(smallGraph());
  const Eigen::Vector3d p(0.5, 0.1, 1.5);
  const ExplorationOutput out = h.step(gb, p, Eigen::Vector3d::UnitX());
  ASSERT_EQ(out.kind, GoalKind::Direct) << out.note;
  EXPECT_TRUE(out.new_goal);
  EXPECT_GT(out.goal_W.x(), p.x() + 1.0) << out.goal_W.transpose();
  EXPECT_LE((out.goal_W - p).norm(), gb.planner().config().traverse_length_max_m + 1e-9);
  ASSERT_FALSE(out.path_W.empty());
  // Every vertex of the local graph keeps the D*+ clearance (cost layer).
  planner::CostMap& layer = h.sharedCostLayer();
  const auto& g = gb.planner().lastLocalGraph().graph;
  ASSERT_GT(g.size(), 5u);
  for (gbplanner::VertexId v = 1; v < g.size(); ++v) EXPECT_TRUE(layer.traversable(layer.cellOf(g.vertex(v).p_W)));
  // The next scan keeps the goal (far from it yet).
  const ExplorationOutput kept = h.step(gb, p, Eigen::Vector3d::UnitX(), 0.1);
  EXPECT_FALSE(kept.new_goal);
  EXPECT_EQ(kept.goal_W, out.goal_W);
  EXPECT_EQ(gb.localIterations(), 1u);
}

TEST(GraphBased, ClosedWorldEndsExploration) {
  Harness h(smallMapConfig());
  buildWorld(h.map(), {{-20, 44, -10, 9, 0, 15}}, {});
  GraphBasedStrategy gb(smallGraph());
  const Eigen::Vector3d p(0.5, 0.1, 1.5);
  ExplorationOutput out;
  for (int i = 0; i < 10 && !out.no_reachable_frontier; ++i) out = h.step(gb, p, Eigen::Vector3d::UnitX(), 0.1 * i);
  EXPECT_TRUE(out.no_reachable_frontier) << out.note;
  EXPECT_EQ(out.kind, GoalKind::None);
  // GBPlanner's count: max_low_gain_iters local rounds without a frontier, then the global graph.
  EXPECT_EQ(gb.localIterations(), static_cast<std::uint64_t>(gb.planner().config().max_low_gain_iters));
  EXPECT_EQ(gb.globalIterations(), 1u);
}

TEST(StrategyField, ValidationNamesTheField) {
  mission::MissionPlan plan;
  plan.plan_id = "p";
  for (const char* ok : {"incremental_frontier", "nearest_frontier", "graph_based"}) {
    plan.exploration.strategy = ok;
    EXPECT_TRUE(mission::validatePlan(plan).empty()) << ok;
  }
  plan.exploration.strategy = "gbplanner";
  const auto issues = mission::validatePlan(plan);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "exploration.strategy");
  EXPECT_NE(issues[0].message.find("'gbplanner'"), std::string::npos) << issues[0].message;
  EXPECT_TRUE(makeGoalStrategy("graph_based", ExplorationPipelineConfig{}) != nullptr);
  EXPECT_TRUE(makeGoalStrategy("gbplanner", ExplorationPipelineConfig{}) == nullptr);
}

}  // namespace
}  // namespace mcq::autonomy
