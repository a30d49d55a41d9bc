// The exploration step's copy for the live view (ExplorationInput::view,
// ExplorationView; docs/foxglove.md): it holds the frontier sets and the
// coarse occupied map, and asking for it changes nothing the step decides.
#include <gtest/gtest.h>

#include <cmath>

#include "autonomy/exploration_pipeline.hpp"

namespace mcq::autonomy {
namespace {

// A corridor along +x (y in [-2, 2] m, z in [0, 3] m, closed at x = -3 m),
// seen out to x = 12 m: its far end is a frontier ahead of the vehicle.
std::vector<Eigen::Vector3f> corridorScan(double x_max) {
  std::vector<Eigen::Vector3f> pts;
  for (double x = -3.0; x <= x_max; x += 0.1) {
    for (double s = -2.0; s <= 2.0; s += 0.1) {
      pts.emplace_back(x, s, 0.0);
      pts.emplace_back(x, s, 3.0);
    }
    for (double z = 0.0; z <= 3.0; z += 0.1) {
      pts.emplace_back(x, -2.0, z);
      pts.emplace_back(x, 2.0, z);
    }
  }
  for (double y = -2.0; y <= 2.0; y += 0.1)
    for (double z = 0.0; z <= 3.0; z += 0.1) pts.emplace_back(-3.0, y, z);
  return pts;
}

ExplorationInput inputAt(int i, bool view) {
  ExplorationInput in;
  in.t_s = 0.1 * i;
  const Eigen::Vector3d p(0.2 * i, 0.0, 1.5);  // flying +x, the scan reaching further each time
  in.points_W = corridorScan(12.0 + 0.2 * i);
  in.origin_W = p;
  in.p_W = p;
  in.v_fwd_W = Eigen::Vector3d::UnitX();
  in.view = view;
  return in;
}

TEST(ExplorationView, AskingForTheViewChangesNothingTheStepDecides) {
  ExplorationPipeline with_view{ExplorationPipelineConfig{}};
  ExplorationPipeline without{ExplorationPipelineConfig{}};
  int views = 0;
  for (int i = 0; i < 20; ++i) {
    const ExplorationOutput a = with_view.run(inputAt(i, i % 5 == 0));
    const ExplorationOutput b = without.run(inputAt(i, false));
    EXPECT_EQ(a.view.has_value(), i % 5 == 0);
    EXPECT_FALSE(b.view);
    views += a.view ? 1 : 0;
    EXPECT_EQ(a.kind, b.kind) << i;
    EXPECT_EQ(a.goal_W, b.goal_W) << i;
    EXPECT_EQ(a.path_W, b.path_W) << i;
    EXPECT_EQ(a.new_goal, b.new_goal) << i;
    EXPECT_EQ(a.frontiers_direct, b.frontiers_direct) << i;
    EXPECT_EQ(a.frontiers_indirect, b.frontiers_indirect) << i;
    EXPECT_EQ(a.explored_volume_m3, b.explored_volume_m3) << i;
    EXPECT_EQ(a.home_path_length_m, b.home_path_length_m) << i;
  }
  EXPECT_EQ(views, 4);
  EXPECT_EQ(with_view.mapper().knownCellCount(), without.mapper().knownCellCount());
}

TEST(ExplorationView, HoldsTheFrontierSetsAndTheOccupiedCubesOfTheWalls) {
  ExplorationPipelineConfig c;
  ExplorationPipeline pipe(c);
  ExplorationOutput out;
  for (int i = 0; i < 5; ++i) out = pipe.run(inputAt(i, i == 4));
  ASSERT_TRUE(out.view);
  const ExplorationView& v = *out.view;
  // The sets are Alg. 2's: as many as the step counted, at cluster view points.
  EXPECT_EQ(v.direct_count, out.frontiers_direct);
  EXPECT_EQ(v.indirect_count, out.frontiers_indirect);
  EXPECT_EQ(v.direct_W.size(), v.direct_count);
  EXPECT_EQ(v.indirect_W.size(), v.indirect_count);
  ASSERT_GT(v.direct_count + v.indirect_count, 0u);
  for (const auto* set : {&v.direct_W, &v.indirect_W})
    for (const auto& p : *set) EXPECT_TRUE(p.allFinite());
  // The goal flown is one of the direct view points.
  ASSERT_EQ(out.kind, GoalKind::Direct) << out.note;
  bool goal_in_d = false;
  for (const auto& p : v.direct_W) goal_in_d |= (p.cast<double>() - out.goal_W).norm() < 1e-3;
  EXPECT_TRUE(goal_in_d);
  // Cubes of 4 map cells (0.8 m) along the walls, floor, ceiling and the closed end.
  EXPECT_FLOAT_EQ(v.cube_m, 0.8f);
  EXPECT_EQ(v.occupied_W.size(), v.occupied_count);
  ASSERT_GT(v.occupied_count, 100u);
  const double res = pipe.mapper().tree().getResolution();
  for (const auto& p : v.occupied_W) {
    EXPECT_GE(p.y(), -2.0 - v.cube_m) << p.transpose();
    EXPECT_LE(p.y(), 2.0 + v.cube_m) << p.transpose();
    EXPECT_GE(p.z(), 0.0 - v.cube_m) << p.transpose();
    EXPECT_LE(p.z(), 3.0 + v.cube_m) << p.transpose();
    EXPECT_GE(p.x(), -3.0 - v.cube_m) << p.transpose();
    // On the cube grid: a centre is half a cube off a multiple of the cube size.
    for (int k = 0; k < 3; ++k) {
      const double q = (p[k] - 0.5 * v.cube_m) / v.cube_m;
      EXPECT_NEAR(q, std::round(q), 1e-3 / res) << p.transpose();
    }
  }
  // A cube is listed once.
  for (std::size_t i = 1; i < v.occupied_W.size(); ++i)
    EXPECT_GT((v.occupied_W[i] - v.occupied_W[i - 1]).norm(), 0.1f);
}

TEST(ExplorationView, NoCoarseMapWhenItsCubeSizeIsZero) {
  ExplorationPipelineConfig c;
  c.view_cube_cells = 0;
  ExplorationPipeline pipe(c);
  const ExplorationOutput out = pipe.run(inputAt(0, true));
  ASSERT_TRUE(out.view);
  EXPECT_EQ(out.view->occupied_count, 0u);
  EXPECT_TRUE(out.view->occupied_W.empty());
  EXPECT_EQ(out.view->cube_m, 0.0f);
  EXPECT_GT(out.view->direct_count + out.view->indirect_count, 0u);
}

}  // namespace
}  // namespace mcq::autonomy
