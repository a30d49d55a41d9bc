// Artificial potential field: repulsion from a wall, never toward it.
#include <gtest/gtest.h>

#include <cmath>

#include "control/potential_field.hpp"

using namespace mcq::control;

namespace {
// Wall x = x_wall (relative to the vehicle), a 4 m x 4 m grid of points, 0.1 m pitch.
std::vector<Eigen::Vector3f> wall(double x_wall) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j)
      pts.emplace_back(static_cast<float>(x_wall), 0.1f * i, 0.1f * j);
  return pts;
}
}  // namespace

TEST(ControlPotentialField, SinglePointMatchesFormula) {
  PotentialFieldConfig cfg;
  cfg.influence_radius_m = 2.0;
  cfg.repulsive_gain = 1.5;
  PotentialField apf(cfg);
  const Eigen::Vector3d f = apf.repulsiveForce({Eigen::Vector3f(0.0f, 0.5f, 0.0f)});
  // L (1 - 0.5/2)^2 along -y
  EXPECT_NEAR(f.y(), -1.5 * 0.75 * 0.75, 1e-6);
  EXPECT_NEAR(f.x(), 0.0, 1e-12);
  EXPECT_NEAR(apf.repulsiveForce({Eigen::Vector3f(2.5f, 0.f, 0.f)}).norm(), 0.0, 1e-12);
}

TEST(ControlPotentialField, PushesAwayFromWallWithoutGoal) {
  PotentialField apf;
  const Eigen::Vector3d p(1.0, 2.0, 3.0);
  const PotentialFieldOutput o = apf.update(p, p, wall(0.8), 0.05);
  EXPECT_GT(o.points_used, 100);
  EXPECT_LT(o.force_W.x(), -0.5);  // away from the wall at +x
  EXPECT_NEAR(o.force_W.y(), 0.0, 1e-6);
  EXPECT_LT(o.p_ref_W.x(), p.x());
}

TEST(ControlPotentialField, NeverTowardWallWhenGoalIsBehindIt) {
  // Goal straight through the wall: close to the wall the reference must not move into it.
  PotentialFieldConfig cfg;
  cfg.repulsive_gain = 2.0;
  cfg.max_attractive_m = 1.0;
  PotentialField apf(cfg);
  const double wall_x_W = 3.0;
  for (double px = 0.0; px < 2.6; px += 0.1) {
    apf.reset();
    const Eigen::Vector3d p(px, 0, 0);
    const PotentialFieldOutput o = apf.update(p, Eigen::Vector3d(10, 0, 0), wall(wall_x_W - px), 0.05);
    if (wall_x_W - px < 1.0) {
      EXPECT_LE(o.force_W.x(), 1e-9) << "distance " << wall_x_W - px;
    }
    EXPECT_LT(o.p_ref_W.x(), wall_x_W - 0.3) << "reference inside the wall margin";
  }
}

TEST(ControlPotentialField, SlidesAlongWallTowardGoal) {
  PotentialField apf;
  const PotentialFieldOutput o =
      apf.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 5, 0), wall(1.0), 0.05);
  EXPECT_LE(o.force_W.x(), 0.0);  // never toward the wall
  EXPECT_GT(o.force_W.y(), 0.3);  // still progresses
  EXPECT_NEAR(o.force_W.norm(), PotentialFieldConfig{}.step_m, 1e-9);  // normalised
}

TEST(ControlPotentialField, RateOfChangeIsSaturated) {
  PotentialFieldConfig cfg;
  cfg.max_rate_m_s = 2.0;
  cfg.step_m = 10.0;  // no normalisation effect on the check below
  PotentialField apf(cfg);
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  apf.update(p, Eigen::Vector3d(1, 0, 0), {}, 0.05);
  // The goal flips from +x to -x: the raw force jumps by 2 m, the saturated one moves by
  // 2.0 m/s * 0.05 s per call, so it takes 10 calls to cross zero and 20 to settle.
  for (int i = 1; i <= 25; ++i) {
    const PotentialFieldOutput o = apf.update(p, Eigen::Vector3d(-1, 0, 0), {}, 0.05);
    if (i < 10) {
      EXPECT_GT(o.force_W.x(), 0.0) << i;
    }
    if (i > 10) {
      EXPECT_LT(o.force_W.x(), 0.0) << i;
    }
  }
}

TEST(ControlPotentialField, StopsAtWaypointWithoutObstacles) {
  PotentialField apf;
  const Eigen::Vector3d p(1, 1, 1);
  const PotentialFieldOutput o = apf.update(p, p + Eigen::Vector3d(0.2, 0, 0), {}, 0.05);
  EXPECT_NEAR((o.p_ref_W - (p + Eigen::Vector3d(0.2, 0, 0))).norm(), 0.0, 1e-9);
}
