#pragma once
// NMPC position controller (paper Sec. "Nonlinear Model Predictive Control"): the
// problem of nmpc_problem.hpp solved by PANOC inside an augmented-Lagrangian outer
// loop for the input-rate constraints (paper Eqs. 5-6), as Optimization Engine does.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "control/errors.hpp"
#include "control/nmpc_model.hpp"
#include "control/nmpc_problem.hpp"
#include "control/panoc.hpp"

namespace mcq::control {

struct NmpcConfig {
  NmpcModelConfig model;
  NmpcWeights weights;
  NmpcBounds bounds;
  // Inner solver (its now_s is set from now_s below). Tolerance 1e-3 on the gradient-like
  // residual: u_0 then agrees with a 1e-6 solve to ~1e-4 (docs/control.md).
  PanocConfig panoc = [] {
    PanocConfig p;
    p.tolerance = 1e-3;
    return p;
  }();
  double initial_penalty = 1000.0;      // c_0 of the augmented Lagrangian
  double penalty_factor = 10.0;         // c <- factor * c when infeasibility stalls
  double sufficient_decrease = 0.1;     // ... i.e. did not shrink by this ratio
  int max_outer_iterations = 8;
  double constraint_tolerance_rad = 1e-3;  // accepted rate-constraint violation (u_0 is clamped)
  int max_inner_iterations_total = 1000;   // iteration cap over all outer iterations
  // Optional time cap: the process layer supplies the clock; the library never reads one.
  std::function<double()> now_s;
  double max_solve_time_s = 0.0;        // <= 0: no time cap
};

// Throws ControlConfigError naming the first bad field.
void validate(const NmpcConfig& config);

struct NmpcResult {
  NmpcInput u0 = NmpcInput::Zero();  // [T m/s^2, phi_ref rad, theta_ref rad] to apply now
  double cost = 0.0;                 // tracking cost (without the constraint term)
  double residual = 0.0;             // last PANOC fixed-point residual
  double rate_violation_rad = 0.0;   // max |du| - du_max over the horizon (<= 0: satisfied)
  int inner_iterations = 0;          // PANOC iterations summed over outer iterations
  int outer_iterations = 0;
  double penalty = 0.0;
  bool converged = false;
  bool time_capped = false;
  bool iteration_capped = false;
};

struct NmpcStatistics {
  long solves = 0;
  long time_capped = 0;        // solves stopped by max_solve_time_s (best iterate returned)
  long iteration_capped = 0;
  long not_converged = 0;
};

class Nmpc {
 public:
  explicit Nmpc(NmpcConfig config = {});

  // x0 and ref in the yaw-compensated frame; u_prev is the input applied last period.
  // Warm-started from the previous solution shifted by one step.
  NmpcResult solve(const NmpcState& x0, const NmpcReference& ref, const NmpcInput& u_prev);
  // With a reference state per step (size N + 1, index 0 unused).
  NmpcResult solve(const NmpcState& x0, const std::vector<NmpcState>& refs,
                   const NmpcInput& u_prev);

  void resetWarmStart();  // next solve starts from hover inputs
  const Eigen::VectorXd& inputs() const { return z_; }  // [u_0 ... u_{N-1}] of last solve
  std::vector<NmpcState> predictedStates() const;
  const NmpcStatistics& statistics() const { return stats_; }
  const NmpcConfig& config() const { return config_; }
  NmpcProblem& problem() { return problem_; }
  const NmpcProblem& problem() const { return problem_; }  // data of the last solve

 private:
  NmpcResult solveLoaded(const NmpcInput& u_prev);  // problem data already set

  NmpcConfig config_;
  NmpcProblem problem_;
  Panoc panoc_;
  Eigen::VectorXd z_, y_, y_next_, delta_;
  bool warm_ = false;
  NmpcStatistics stats_;
};

}  // namespace mcq::control
