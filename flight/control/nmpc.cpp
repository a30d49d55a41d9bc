#include "control/nmpc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace mcq::control {

namespace {
void require(bool ok, const char* field, const char* what) {
  if (!ok) throw ControlConfigError(std::string("NmpcConfig.") + field + ": " + what);
}
}  // namespace

void validate(const NmpcConfig& c) {
  const NmpcModelConfig& m = c.model;
  require(m.horizon >= 1 && m.horizon <= 1000, "model.horizon", "must be in [1, 1000]");
  require(m.dt_s > 0.0 && std::isfinite(m.dt_s), "model.dt_s", "must be > 0");
  require(m.gravity_m_s2 > 0.0, "model.gravity_m_s2", "must be > 0");
  require(m.tau_roll_s > 0.0, "model.tau_roll_s", "must be > 0");
  require(m.tau_pitch_s > 0.0, "model.tau_pitch_s", "must be > 0");
  require(m.drag_1_s.allFinite() && (m.drag_1_s.array() >= 0.0).all(), "model.drag_1_s",
          "must be finite and >= 0");
  const NmpcBounds& b = c.bounds;
  require(b.thrust_min_m_s2 < b.thrust_max_m_s2, "bounds.thrust_min_m_s2",
          "must be below thrust_max_m_s2");
  require(b.roll_max_rad > 0.0 && b.pitch_max_rad > 0.0, "bounds.roll_max_rad/pitch_max_rad",
          "must be > 0");
  require(b.droll_max_rad > 0.0 && b.dpitch_max_rad > 0.0,
          "bounds.droll_max_rad/dpitch_max_rad", "must be > 0");
  require((c.weights.state.array() >= 0.0).all() && (c.weights.input.array() >= 0.0).all() &&
              (c.weights.input_rate.array() >= 0.0).all() && c.weights.terminal_factor >= 0.0,
          "weights", "must be >= 0");
  require(c.panoc.lbfgs_memory >= 1, "panoc.lbfgs_memory", "must be >= 1");
  require(c.panoc.tolerance > 0.0, "panoc.tolerance", "must be > 0");
  require(c.initial_penalty > 0.0, "initial_penalty", "must be > 0");
  require(c.penalty_factor > 1.0, "penalty_factor", "must be > 1");
  require(c.max_outer_iterations >= 1, "max_outer_iterations", "must be >= 1");
  require(c.max_inner_iterations_total >= 1, "max_inner_iterations_total", "must be >= 1");
}

Nmpc::Nmpc(NmpcConfig config)
    : config_((validate(config), std::move(config))),
      problem_(config_.model, config_.weights, config_.bounds),
      panoc_(config_.panoc) {
  panoc_.mutableConfig().now_s = config_.now_s;
  const int n = config_.model.horizon;
  z_.setZero(3 * n);
  y_.setZero(2 * n);
  y_next_.setZero(2 * n);
  delta_.setZero(2 * n);
  resetWarmStart();
}

void Nmpc::resetWarmStart() {
  for (int k = 0; k < config_.model.horizon; ++k) {
    z_.segment<3>(3 * k) << config_.model.gravity_m_s2, 0.0, 0.0;
  }
  y_.setZero();
  warm_ = false;
}

std::vector<NmpcState> Nmpc::predictedStates() const {
  std::vector<NmpcState> xs;
  problem_.rollout(z_, xs);
  return xs;
}

NmpcResult Nmpc::solve(const NmpcState& x0, const NmpcReference& ref,
                       const NmpcInput& u_prev) {
  problem_.setData(x0, ref, u_prev);
  return solveLoaded(u_prev);
}

NmpcResult Nmpc::solve(const NmpcState& x0, const std::vector<NmpcState>& refs,
                       const NmpcInput& u_prev) {
  problem_.setData(x0, refs, u_prev);
  return solveLoaded(u_prev);
}

NmpcResult Nmpc::solveLoaded(const NmpcInput& u_prev) {
  const int n = config_.model.horizon;
  const NmpcBounds& b = config_.bounds;
  if (warm_) {
    // Warm start: shift the previous solution by one step, repeat the last input.
    for (int k = 0; k + 1 < n; ++k) {
      z_.segment<3>(3 * k) = z_.segment<3>(3 * (k + 1));
      y_.segment<2>(2 * k) = y_.segment<2>(2 * (k + 1));
    }
  }
  double deadline = std::numeric_limits<double>::infinity();
  if (config_.now_s && config_.max_solve_time_s > 0.0) {
    deadline = config_.now_s() + config_.max_solve_time_s;
  }

  NmpcResult r;
  double c = config_.initial_penalty;
  double prev_infeas = std::numeric_limits<double>::infinity();
  int budget = config_.max_inner_iterations_total;
  for (int outer = 0; outer < config_.max_outer_iterations; ++outer) {
    problem_.setLagrangian(y_, c);
    panoc_.mutableConfig().max_iterations = std::max(1, budget);
    const PanocStatus st = panoc_.solve(problem_, z_, deadline);
    budget -= st.iterations;
    r.inner_iterations += st.iterations;
    r.outer_iterations = outer + 1;
    r.residual = st.residual;
    r.converged = st.converged;
    r.time_capped = st.time_capped;

    // Multiplier update y <- c [ (F + y/c) - P_C(F + y/c) ] and infeasibility
    // ||F - P_C(F + y/c)|| (OpEn ALM), F = rate deltas of paper Eqs. 5-6.
    problem_.rateDeltas(z_, delta_);
    double infeas = 0.0;
    for (int j = 0; j < 2 * n; ++j) {
      const double m = (j % 2 == 0) ? b.droll_max_rad : b.dpitch_max_rad;
      const double w = delta_(j) + y_(j) / c;
      const double pw = std::clamp(w, -m, m);
      y_next_(j) = c * (w - pw);
      infeas = std::max(infeas, std::abs(delta_(j) - pw));
    }
    y_.swap(y_next_);
    r.penalty = c;
    r.rate_violation_rad = problem_.rateViolation(z_);
    if (st.time_capped) break;
    if (budget <= 0) {
      r.iteration_capped = true;
      break;
    }
    if (st.converged && infeas <= config_.constraint_tolerance_rad &&
        r.rate_violation_rad <= config_.constraint_tolerance_rad) {
      break;
    }
    if (infeas > config_.sufficient_decrease * prev_infeas) c *= config_.penalty_factor;
    prev_infeas = infeas;
    if (outer + 1 == config_.max_outer_iterations) r.converged = false;
  }
  r.converged = r.converged && r.rate_violation_rad <= config_.constraint_tolerance_rad;
  warm_ = true;

  r.u0 = z_.segment<3>(0);
  // The applied input always satisfies Eqs. 5-6 exactly (the penalty loop leaves at most
  // constraint_tolerance_rad); clamping here is the safety net.
  r.u0(1) = std::clamp(r.u0(1), u_prev(1) - b.droll_max_rad, u_prev(1) + b.droll_max_rad);
  r.u0(2) = std::clamp(r.u0(2), u_prev(2) - b.dpitch_max_rad, u_prev(2) + b.dpitch_max_rad);
  r.cost = problem_.trackingCost(z_);

  ++stats_.solves;
  if (r.time_capped) ++stats_.time_capped;
  if (r.iteration_capped) ++stats_.iteration_capped;
  if (!r.converged) ++stats_.not_converged;
  return r;
}

}  // namespace mcq::control
