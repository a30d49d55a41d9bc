// Inertial navigation on estimate loss (flight/control/inertial_navigator):
// the mechanisation, the deadline, the order of samples, the fade-out when
// fixes return, and bad configuration. The drift against the simulator's
// model is in test_inertial_navigator_sim.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "control/errors.hpp"
#include "control/inertial_navigator.hpp"

using mcq::control::ImuReading;
using mcq::control::InertialNavigator;
using mcq::control::InertialNavigatorConfig;
using mcq::control::NavigationFix;

namespace {
constexpr double kG = 3.721, kDt = 0.005;

// What a perfect IMU reads for a constant world acceleration a_W at attitude q.
ImuReading imuAt(double t, const Eigen::Vector3d& a_W, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  ImuReading r;
  r.t_s = t;
  r.q_WB = q;
  r.w_B = Eigen::Vector3d(0.01, 0.0, 0.0);
  r.f_B = q.conjugate() * (a_W - Eigen::Vector3d(0, 0, -kG));
  return r;
}
NavigationFix fixAt(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v) { return {t, p, v}; }
}  // namespace

TEST(InertialNavigator, NoStateBeforeTheFirstFixThenTheFixItself) {
  InertialNavigator nav;
  EXPECT_TRUE(nav.onImu(imuAt(0.0, Eigen::Vector3d::Zero())));
  EXPECT_FALSE(nav.valid()) << "nothing to dead-reckon from";
  EXPECT_TRUE(nav.onFix(fixAt(0.0, {1, 2, 3}, {0.5, 0, 0})));
  ASSERT_TRUE(nav.valid());
  const auto s = nav.state();
  EXPECT_EQ(s.p_W, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.v_W, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_FALSE(s.dead_reckoned);
  EXPECT_EQ(s.w_B, Eigen::Vector3d(0.01, 0, 0)) << "rate from the IMU";
}

// Constant acceleration, tilted vehicle: the mechanisation is exact (the
// trapezoid on a constant acceleration), and the state is flagged
// dead-reckoned once the fix is older than the deadline.
TEST(InertialNavigator, DeadReckoningIsExactForAConstantAccelerationAndFlagged) {
  InertialNavigator nav;
  const Eigen::Vector3d a(0.3, -0.2, 0.1), p0(1, 0, 2), v0(0.5, 0.1, 0);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 1, 0).normalized()));
  nav.onImu(imuAt(0.0, a, q));
  nav.onFix(fixAt(0.0, p0, v0));
  for (int k = 1; k <= 400; ++k) {
    const double t = k * kDt;
    nav.onImu(imuAt(t, a, q));
    const auto s = nav.state();
    EXPECT_LT((s.p_W - (p0 + v0 * t + 0.5 * a * t * t)).norm(), 1e-9) << t;
    EXPECT_LT((s.v_W - (v0 + a * t)).norm(), 1e-9) << t;
    EXPECT_EQ(s.dead_reckoned, t > 0.05 + 1e-9) << t;
    EXPECT_NEAR(s.fix_age_s, t, 1e-12);
  }
}

// Lockstep delivers the IMU sample and the fix of a step in either order:
// the state is the same.
TEST(InertialNavigator, TheOrderOfTheFixAndTheImuSampleOfAStepDoesNotMatter) {
  InertialNavigator a, b;
  const Eigen::Vector3d acc(0.1, 0, -0.05);
  for (int k = 0; k < 100; ++k) {
    const double t = k * kDt;
    const bool fix = k < 20 || k >= 60;  // a loss of 40 steps
    const NavigationFix f = fixAt(t, {0.01 * k, 0.002 * k, 1.0}, {2.0, 0.4, 0.0});
    a.onImu(imuAt(t, acc));
    if (fix) a.onFix(f);
    if (fix) b.onFix(f);
    b.onImu(imuAt(t, acc));
    ASSERT_EQ(a.valid(), b.valid());
    const auto sa = a.state(), sb = b.state();
    EXPECT_EQ(sa.p_W, sb.p_W) << k;
    EXPECT_EQ(sa.v_W, sb.v_W) << k;
    EXPECT_EQ(sa.dead_reckoned, sb.dead_reckoned) << k;
  }
}

// Fixes return after a loss with the dead-reckoned state 0.5 m off: the state
// flown does not jump; the error fades out linearly over blend_time_s, and
// fixes during the fade do not restart it.
TEST(InertialNavigator, WhenFixesReturnTheErrorFadesOutWithoutAJump) {
  InertialNavigatorConfig c;
  c.blend_time_s = 1.0;
  InertialNavigator nav(c);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  nav.onImu(imuAt(0.0, zero));
  nav.onFix(fixAt(0.0, zero, zero));
  int k = 1;
  for (; k <= 200; ++k) nav.onImu(imuAt(k * kDt, zero));  // 1 s without fixes, hovering still
  ASSERT_TRUE(nav.state().dead_reckoned);
  EXPECT_LT(nav.state().p_W.norm(), 1e-12);
  const Eigen::Vector3d truth(0.5, 0, 0);  // where the fixes say the vehicle is
  Eigen::Vector3d prev = nav.state().p_W;
  for (; k <= 600; ++k) {
    const double t = k * kDt;
    nav.onImu(imuAt(t, zero));
    nav.onFix(fixAt(t, truth, zero));
    const auto s = nav.state();
    EXPECT_FALSE(s.dead_reckoned);
    EXPECT_LE((s.p_W - prev).norm(), 0.5 * kDt / c.blend_time_s + 1e-12) << "a jump at " << t;
    const double w = std::max(0.0, 1.0 - (t - 200 * kDt - kDt) / c.blend_time_s);
    EXPECT_NEAR(s.p_W.x(), 0.5 - 0.5 * w, 1e-9) << t;
    prev = s.p_W;
  }
  EXPECT_EQ(nav.state().p_W, truth) << "the fade is over";
  EXPECT_LT((nav.lastCorrection_W() - Eigen::Vector3d(-0.5, 0, 0)).norm(), 1e-12) << "the drift of that loss";
}

TEST(InertialNavigator, OldFixesAreNeverUsed) {
  InertialNavigator nav;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  nav.onImu(imuAt(0.0, zero));
  nav.onFix(fixAt(0.0, zero, zero));
  for (int k = 1; k <= 100; ++k) nav.onImu(imuAt(k * kDt, zero));
  // A fix of 0.4 s ago, delivered late: older than the 0.05 s deadline.
  EXPECT_FALSE(nav.onFix(fixAt(0.1, {3, 0, 0}, zero)));
  EXPECT_TRUE(nav.state().dead_reckoned);
  EXPECT_LT(nav.state().p_W.norm(), 1e-12);
  // Older than the last one taken: ignored too.
  EXPECT_TRUE(nav.onFix(fixAt(0.49, {1, 0, 0}, zero)));
  EXPECT_FALSE(nav.onFix(fixAt(0.48, {2, 0, 0}, zero)));
  EXPECT_EQ(nav.ignoredFixes(), 2u);
  EXPECT_FALSE(nav.onImu(imuAt(0.3, zero))) << "an IMU sample older than the last";
}

TEST(InertialNavigator, AGapInTheImuSamplesLeavesNothingToFlyOn) {
  InertialNavigator nav;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  nav.onImu(imuAt(0.0, zero));
  nav.onFix(fixAt(0.0, zero, zero));
  nav.onImu(imuAt(0.05, zero));
  EXPECT_TRUE(nav.valid());
  nav.onImu(imuAt(0.5, zero));  // 0.45 s without IMU: cannot be integrated across
  EXPECT_FALSE(nav.valid());
  nav.onFix(fixAt(0.5, {1, 0, 0}, zero));
  ASSERT_TRUE(nav.valid());
  EXPECT_EQ(nav.state().p_W, Eigen::Vector3d(1, 0, 0));
}

TEST(InertialNavigator, BadConfigurationIsNamed) {
  for (const char* field : {"gravity_m_s2", "fix_deadline_s", "blend_time_s", "max_imu_gap_s"}) {
    InertialNavigatorConfig c;
    const std::string f = field;
    if (f == "gravity_m_s2") c.gravity_m_s2 = 0.0;
    if (f == "fix_deadline_s") c.fix_deadline_s = -1.0;
    if (f == "blend_time_s") c.blend_time_s = std::nan("");
    if (f == "max_imu_gap_s") c.max_imu_gap_s = INFINITY;
    try {
      InertialNavigator nav(c);
      ADD_FAILURE() << field << " accepted";
    } catch (const mcq::control::ControlConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}
