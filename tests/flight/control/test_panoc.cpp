// PANOC on problems with known solutions.
#include <gtest/gtest.h>

#include <cmath>

#include "control/panoc.hpp"

using mcq::control::Box;
using mcq::control::Panoc;
using mcq::control::PanocConfig;
using mcq::control::PanocProblem;

namespace {

// f(u) = 1/2 u'Qu - b'u with diagonal-dominant Q, box [lo, hi].
class BoxQp : public PanocProblem {
 public:
  Eigen::MatrixXd q;
  Eigen::VectorXd b;
  Box box;
  int dimension() const override { return static_cast<int>(b.size()); }
  double cost(const Eigen::VectorXd& u) override { return 0.5 * u.dot(q * u) - b.dot(u); }
  double costAndGradient(const Eigen::VectorXd& u, Eigen::VectorXd& g) override {
    g = q * u - b;
    return cost(u);
  }
  void project(Eigen::VectorXd& u) const override { box.project(u); }
};

// Rosenbrock f = (a - x)^2 + 100 (y - x^2)^2 per consecutive pair.
class Rosenbrock : public PanocProblem {
 public:
  Box box;
  int n = 2;
  int dimension() const override { return n; }
  double cost(const Eigen::VectorXd& u) override {
    double f = 0;
    for (int i = 0; i + 1 < n; ++i)
      f += std::pow(1 - u(i), 2) + 100 * std::pow(u(i + 1) - u(i) * u(i), 2);
    return f;
  }
  double costAndGradient(const Eigen::VectorXd& u, Eigen::VectorXd& g) override {
    g.setZero(n);
    for (int i = 0; i + 1 < n; ++i) {
      const double r = u(i + 1) - u(i) * u(i);
      g(i) += -2 * (1 - u(i)) - 400 * u(i) * r;
      g(i + 1) += 200 * r;
    }
    return cost(u);
  }
  void project(Eigen::VectorXd& u) const override { box.project(u); }
};

}  // namespace

TEST(ControlPanoc, DiagonalQpMatchesClampedSolution) {
  // With diagonal Q the box-constrained minimiser is clamp(b_i / q_ii).
  BoxQp p;
  const int n = 20;
  p.q = Eigen::MatrixXd::Zero(n, n);
  p.b.resize(n);
  for (int i = 0; i < n; ++i) {
    p.q(i, i) = 1.0 + i;  // condition number 20
    p.b(i) = (i % 3 == 0 ? 5.0 : -2.0) * (1.0 + i) + 0.3 * i;
  }
  p.box.lower = Eigen::VectorXd::Constant(n, -1.0);
  p.box.upper = Eigen::VectorXd::Constant(n, 2.0);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  Panoc solver(PanocConfig{});
  const auto st = solver.solve(p, u);
  ASSERT_TRUE(st.converged);
  for (int i = 0; i < n; ++i) {
    const double expect = std::clamp(p.b(i) / p.q(i, i), -1.0, 2.0);
    EXPECT_NEAR(u(i), expect, 1e-5) << i;
  }
}

TEST(ControlPanoc, CoupledQpSatisfiesKktConditions) {
  // Dense SPD Q: check the projected-gradient optimality u = P(u - grad) and the known
  // active set of a 2-D case solved by hand.
  BoxQp p;
  p.q.resize(2, 2);
  p.q << 2.0, 1.0, 1.0, 2.0;
  p.b = Eigen::Vector2d(6.0, 0.0);  // unconstrained minimiser (4, -2)
  p.box.lower = Eigen::Vector2d(-10.0, -1.0);
  p.box.upper = Eigen::Vector2d(10.0, 10.0);
  // y = -1 active: minimise x^2 - x - 6x + 1 ... d/dx: 2x + y - 6 = 0 -> x = 3.5.
  Eigen::VectorXd u = Eigen::Vector2d(0.0, 5.0);
  Panoc solver;
  const auto st = solver.solve(p, u);
  ASSERT_TRUE(st.converged);
  EXPECT_NEAR(u(0), 3.5, 1e-6);
  EXPECT_NEAR(u(1), -1.0, 1e-9);
}

TEST(ControlPanoc, RosenbrockUnconstrainedOptimumInsideBox) {
  Rosenbrock p;
  p.n = 6;
  p.box.lower = Eigen::VectorXd::Constant(6, -2.0);
  p.box.upper = Eigen::VectorXd::Constant(6, 2.0);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(6, -1.2);
  PanocConfig cfg;
  cfg.max_iterations = 2000;
  cfg.tolerance = 1e-8;
  Panoc solver(cfg);
  const auto st = solver.solve(p, u);
  ASSERT_TRUE(st.converged) << st.iterations;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(u(i), 1.0, 1e-5);
}

TEST(ControlPanoc, RosenbrockWithActiveBound) {
  // Box x <= 0.5: on x = 0.5 the best y is 0.25; the x-gradient there is
  // -2(0.5) - 0 = -1 < 0, so x = 0.5 stays active: known optimum (0.5, 0.25).
  Rosenbrock p;
  p.box.lower = Eigen::Vector2d(-2.0, -2.0);
  p.box.upper = Eigen::Vector2d(0.5, 2.0);
  Eigen::VectorXd u = Eigen::Vector2d(-1.5, 2.0);
  PanocConfig cfg;
  cfg.max_iterations = 2000;
  cfg.tolerance = 1e-9;
  Panoc solver(cfg);
  const auto st = solver.solve(p, u);
  ASSERT_TRUE(st.converged);
  EXPECT_NEAR(u(0), 0.5, 1e-9);
  EXPECT_NEAR(u(1), 0.25, 1e-6);
  EXPECT_NEAR(st.cost, 0.25, 1e-8);
}

TEST(ControlPanoc, IterationCapReturnsFeasibleIterate) {
  Rosenbrock p;
  p.box.lower = Eigen::Vector2d(-2.0, -2.0);
  p.box.upper = Eigen::Vector2d(0.5, 2.0);
  Eigen::VectorXd u = Eigen::Vector2d(-1.5, 2.0);
  PanocConfig cfg;
  cfg.max_iterations = 3;
  Panoc solver(cfg);
  const auto st = solver.solve(p, u);
  EXPECT_TRUE(st.iteration_capped);
  EXPECT_FALSE(st.converged);
  EXPECT_LE(u(0), 0.5);
  EXPECT_GE(u(0), -2.0);
}

TEST(ControlPanoc, TimeCapUsesSuppliedClock) {
  // A fake clock that advances 1 ms per reading: a 5 ms budget stops after a few reads.
  Rosenbrock p;
  p.n = 6;
  p.box.lower = Eigen::VectorXd::Constant(6, -2.0);
  p.box.upper = Eigen::VectorXd::Constant(6, 2.0);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(6, -1.2);
  double fake_t = 0.0;
  PanocConfig cfg;
  cfg.tolerance = 1e-12;
  cfg.now_s = [&fake_t]() { return fake_t += 1e-3; };
  Panoc solver(cfg);
  const auto st = solver.solve(p, u, 0.005);
  EXPECT_TRUE(st.time_capped);
  EXPECT_LE(st.iterations, 6);
}
