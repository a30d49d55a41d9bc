// NMPC: adjoint gradient, agreement with Ipopt, rate constraints after the ALM loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "control/nmpc.hpp"
#include "ipopt_reference.hpp"

using namespace mcq::control;

namespace {

struct Case {
  const char* name;
  NmpcState x0;
  NmpcReference ref;
  NmpcInput u_prev;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  NmpcState hover = NmpcState::Zero();
  NmpcReference r;
  // 1: small step, constraints inactive.
  r.p_C = Eigen::Vector3d(0.3, -0.2, 0.1);
  c.push_back({"small_step", hover, r, NmpcInput(3.721, 0, 0)});
  // 2: 5 m step forward: roll/pitch bounds and rate constraints active.
  r.p_C = Eigen::Vector3d(5.0, 0.0, 0.0);
  c.push_back({"step_5m", hover, r, NmpcInput(3.721, 0, 0)});
  // 3: diagonal step with climb, moving reference, tilted start.
  NmpcState x = NmpcState::Zero();
  x.segment<3>(3) << 0.5, -0.3, 0.2;
  x(6) = 0.1;
  x(7) = -0.05;
  r.p_C = Eigen::Vector3d(-2.0, 3.0, 1.5);
  r.v_C = Eigen::Vector3d(0.2, 0.1, 0.0);
  c.push_back({"diag_moving", x, r, NmpcInput(4.0, 0.1, -0.05)});
  // 4: descent (thrust lower bound relevant).
  r.p_C = Eigen::Vector3d(0.0, 0.0, -3.0);
  r.v_C.setZero();
  c.push_back({"descent", hover, r, NmpcInput(3.721, 0, 0)});
  return c;
}

NmpcConfig testConfig() {
  NmpcConfig cfg;
  cfg.panoc.tolerance = 1e-6;
  cfg.panoc.max_iterations = 5000;
  cfg.max_inner_iterations_total = 20000;
  cfg.constraint_tolerance_rad = 1e-5;
  cfg.max_outer_iterations = 12;
  return cfg;
}

}  // namespace

TEST(ControlNmpc, AdjointGradientMatchesFiniteDifferences) {
  NmpcConfig cfg = testConfig();
  NmpcProblem p(cfg.model, cfg.weights, cfg.bounds);
  const Case c = cases()[2];
  p.setData(c.x0, c.ref, c.u_prev);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(2 * cfg.model.horizon, 0.3);
  p.setLagrangian(y, 50.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-0.2, 0.2);
  Eigen::VectorXd z(3 * cfg.model.horizon);
  for (int k = 0; k < cfg.model.horizon; ++k) z.segment<3>(3 * k) << 3.7 + 5 * d(rng), d(rng), d(rng);
  Eigen::VectorXd g(z.size());
  p.costAndGradient(z, g);
  for (int i = 0; i < z.size(); ++i) {
    const double h = 1e-6;
    Eigen::VectorXd zp = z, zm = z;
    zp(i) += h;
    zm(i) -= h;
    const double fd = (p.cost(zp) - p.cost(zm)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "index " << i;
  }
}

TEST(ControlNmpc, PredictStepIsPaperEq4Euler) {
  NmpcModelConfig m;
  NmpcState x = NmpcState::Zero();
  x(7) = 0.2;  // pitched forward
  const NmpcState xn = predictStep(m, x, NmpcInput(4.0, 0.1, 0.2));
  EXPECT_NEAR(xn(3), m.dt_s * 4.0 * std::sin(0.2), 1e-12);   // forward acceleration
  EXPECT_NEAR(xn(5), m.dt_s * (4.0 * std::cos(0.2) - m.gravity_m_s2), 1e-12);
  EXPECT_NEAR(xn(6), m.dt_s / m.tau_roll_s * m.gain_roll * 0.1, 1e-12);
  EXPECT_NEAR(xn(7), 0.2 + m.dt_s / m.tau_pitch_s * (m.gain_pitch * 0.2 - 0.2), 1e-12);
}

TEST(ControlNmpc, SameOptimumAsIpopt) {
  // Tolerances: tracking cost within 1e-4 relative, every u_0 component within 2e-3
  // (the ALM leaves <= 1e-5 rad rate violation; Ipopt enforces Eqs. 5-6 exactly).
  for (const Case& c : cases()) {
    NmpcConfig cfg = testConfig();
    Nmpc nmpc(cfg);
    const NmpcResult r = nmpc.solve(c.x0, c.ref, c.u_prev);
    EXPECT_TRUE(r.converged) << c.name;
    EXPECT_LE(r.rate_violation_rad, 1e-5) << c.name;
    const reference::IpoptResult ip = reference::solveWithIpopt(nmpc.problem());
    ASSERT_TRUE(ip.success) << c.name << " status " << ip.status;
    std::printf("%-12s PANOC cost %.8f (%d inner, %d outer, viol %.1e)  Ipopt cost %.8f (%d it)  |du0| %.1e\n",
                c.name, r.cost, r.inner_iterations, r.outer_iterations, r.rate_violation_rad,
                ip.cost, ip.iterations, (r.u0 - ip.z.head<3>()).lpNorm<Eigen::Infinity>());
    EXPECT_NEAR(r.cost, ip.cost, 1e-4 * std::max(1.0, ip.cost)) << c.name;
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.u0(j), ip.z(j), 2e-3) << c.name << " u0 " << j;
    // Also the whole input sequence, loosely.
    EXPECT_LT((nmpc.inputs() - ip.z).lpNorm<Eigen::Infinity>(), 1e-2) << c.name;
  }
}

TEST(ControlNmpc, RateConstraintsHoldAfterPenaltyLoopAndWouldBeViolatedWithout) {
  NmpcConfig cfg = testConfig();
  const Case c = cases()[1];  // 5 m step
  // Without the constraint term the optimum breaks Eqs. 5-6 (so the test can fail).
  {
    NmpcProblem p(cfg.model, cfg.weights, cfg.bounds);
    p.setData(c.x0, c.ref, c.u_prev);
    p.setLagrangian(Eigen::VectorXd::Zero(2 * cfg.model.horizon), 0.0);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(3 * cfg.model.horizon);
    for (int k = 0; k < cfg.model.horizon; ++k) z(3 * k) = 3.721;
    Panoc panoc(cfg.panoc);
    panoc.solve(p, z);
    EXPECT_GT(p.rateViolation(z), 0.01);
  }
  Nmpc nmpc(cfg);
  const NmpcResult r = nmpc.solve(c.x0, c.ref, c.u_prev);
  EXPECT_LE(r.rate_violation_rad, 1e-5);
  EXPECT_GT(r.outer_iterations, 1);
  EXPECT_LE(std::abs(r.u0(2) - c.u_prev(2)), cfg.bounds.dpitch_max_rad + 1e-12);
  EXPECT_GT(r.u0(2), 0.0);  // pitch forward toward +x
}

TEST(ControlNmpc, DefaultSettingsWarmStartedSequence) {
  // Production settings (tolerance 1e-5, ALM tolerance 1e-4): a receding-horizon
  // sequence on the model itself converges toward the target within the iteration cap.
  NmpcConfig cfg;
  Nmpc nmpc(cfg);
  NmpcState x = NmpcState::Zero();
  NmpcInput u(3.721, 0, 0);
  NmpcReference ref;
  const Eigen::Vector3d target(3.0, -2.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    ref.p_C = target - x.segment<3>(0);
    NmpcState xr = x;
    xr.segment<3>(0).setZero();
    const NmpcResult r = nmpc.solve(xr, ref, u);
    EXPECT_LE(std::abs(r.u0(1) - u(1)), cfg.bounds.droll_max_rad + 1e-12);
    EXPECT_LE(r.u0(0), cfg.bounds.thrust_max_m_s2);
    u = r.u0;
    x = predictStep(cfg.model, x, u);
  }
  EXPECT_LT((x.segment<3>(0) - target).norm(), 0.05);
  EXPECT_EQ(nmpc.statistics().solves, 200);
}

TEST(ControlNmpc, TimeCapReturnsBestIterateAndCounts) {
  NmpcConfig cfg = testConfig();
  double fake_t = 0.0;
  cfg.now_s = [&fake_t]() { return fake_t += 1e-4; };
  cfg.max_solve_time_s = 1e-3;
  Nmpc nmpc(cfg);
  const Case c = cases()[1];
  const NmpcResult r = nmpc.solve(c.x0, c.ref, c.u_prev);
  EXPECT_TRUE(r.time_capped);
  EXPECT_EQ(nmpc.statistics().time_capped, 1);
  EXPECT_LE(r.u0(0), cfg.bounds.thrust_max_m_s2);
  EXPECT_LE(std::abs(r.u0(2) - c.u_prev(2)), cfg.bounds.dpitch_max_rad + 1e-12);
}
