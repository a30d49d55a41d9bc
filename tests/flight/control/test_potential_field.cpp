// Artificial potential field: repulsion from a wall, never toward it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

// --- A hold's equilibrium p* = hold + F_r(p*) (PotentialField::holdEquilibrium) ---

namespace {
// Two walls y = +-half_width (relative to the hold's y = 0), 4 m x 4 m, 0.1 m pitch,
// seen from a hold at y = offset.
std::vector<Eigen::Vector3f> tube(double half_width, double offset) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j)
      for (double w : {-half_width, half_width})
        pts.emplace_back(0.1f * i, static_cast<float>(w - offset), 0.1f * j);
  return pts;
}
// F_r at x relative to the points' origin.
Eigen::Vector3d repulsionAt(const PotentialField& apf, const std::vector<Eigen::Vector3f>& pts,
                            const Eigen::Vector3d& x) {
  std::vector<Eigen::Vector3f> rel;
  for (const auto& q : pts) rel.push_back(q - x.cast<float>());
  return apf.repulsiveForce(rel);
}
}  // namespace

TEST(ControlPotentialField, HoldEquilibriumWithoutPointsIsTheHold) {
  const PotentialField apf;
  const HoldEquilibrium h = apf.holdEquilibrium(Eigen::Vector3d(1, 2, 3), {});
  EXPECT_TRUE(h.converged);
  EXPECT_EQ(h.iterations, 0);
  EXPECT_EQ(h.points_used, 0);
  EXPECT_EQ(h.p_W, Eigen::Vector3d(1, 2, 3));
}

TEST(ControlPotentialField, HoldEquilibriumBetweenTwoWallsWhereTheOldLoopDiverges) {
  // Walls 2.5 m either side of the axis, the hold 0.5 m off it.
  const PotentialField apf;
  const auto pts = tube(2.5, 0.5);
  const Eigen::Vector3d hold(0, 0.5, 0);
  const HoldEquilibrium h = apf.holdEquilibrium(hold, pts);
  ASSERT_TRUE(h.converged);
  const Eigen::Vector3d x = h.p_W - hold;
  // The definition: p* - hold = F_r(p*), and pushed back toward the axis.
  EXPECT_NEAR((x - repulsionAt(apf, pts, x)).norm(), 0.0, 2e-3);
  EXPECT_LT(x.y(), -0.1);
  EXPECT_GT(h.p_W.y(), -0.5);
  // The old reference hold + F_r(p) moved with the vehicle by dF_r/dp: more than 1 here ...
  const double d = 0.01;
  const double gain = (repulsionAt(apf, pts, x + Eigen::Vector3d(0, d, 0)).y() -
                       repulsionAt(apf, pts, x - Eigen::Vector3d(0, d, 0)).y()) / (2 * d);
  std::printf("between walls 5 m apart: p* - hold = %.3f m, dF_r,y/dy at p* = %.2f\n", x.y(), gain);
  EXPECT_LT(gain, -1.0);
  // ... so its fixed-point iteration (the vehicle reaching each reference in turn) runs away.
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();
  double last_step = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d next = repulsionAt(apf, pts, xi);
    last_step = (next - xi).norm();
    xi = next;
  }
  EXPECT_GT(last_step, 0.1);
}

TEST(ControlPotentialField, HoldEquilibriumMovesAwayFromAWallAndIsFinite) {
  const PotentialField apf;
  const auto pts = wall(1.2);  // x = 1.2 m from the hold
  const HoldEquilibrium h = apf.holdEquilibrium(Eigen::Vector3d::Zero(), pts);
  ASSERT_TRUE(h.converged);
  EXPECT_LT(h.p_W.x(), -0.1);
  EXPECT_NEAR(h.p_W.y(), 0.0, 1e-3);
  EXPECT_NEAR((h.p_W - repulsionAt(apf, pts, h.p_W)).norm(), 0.0, 2e-3);
  // Non-finite points are skipped, a non-finite start is the hold.
  auto bad = pts;
  bad.emplace_back(std::nanf(""), 0.f, 0.f);
  const HoldEquilibrium b =
      apf.holdEquilibrium(Eigen::Vector3d::Zero(), bad, Eigen::Vector3d::Constant(std::nan("")));
  EXPECT_TRUE(b.p_W.allFinite());
  EXPECT_NEAR((b.p_W - h.p_W).norm(), 0.0, 1e-6);
}
