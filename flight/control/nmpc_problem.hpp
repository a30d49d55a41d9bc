#pragma once
// The NMPC optimal-control problem as a PANOC problem: single shooting over the
// stacked inputs z = [u_0 ... u_{N-1}], the cost C of the paper's Sec. 6.1.1
// "Nonlinear Model Predictive Control of the Coaxial Quadrotor" (unnumbered) plus an
// augmented-Lagrangian term for the input-rate constraints (paper Eqs. 5-6).
#include <Eigen/Core>
#include <vector>

#include "control/nmpc_model.hpp"
#include "control/panoc.hpp"

namespace mcq::control {

struct NmpcWeights {
  // Diagonal weights in the style of Lindqvist et al. 2020 (values in docs/control.md).
  // Fixed for the whole flight: the paper calls W_x, W_u, W_du "adaptive" without
  // saying how they adapt (docs/control.md, "Differences from the paper").
  NmpcState state = (NmpcState() << 10.0, 10.0, 12.0, 4.0, 4.0, 4.0, 1.0, 1.0).finished();
  double terminal_factor = 5.0;  // W_x,N = terminal_factor * W_x
  NmpcInput input = NmpcInput(1.0, 2.0, 2.0);         // W_u on (u - u_ref), u_ref = [g,0,0]
  NmpcInput input_rate = NmpcInput(2.0, 10.0, 10.0);  // W_du on (u_k - u_{k-1})
};

struct NmpcBounds {
  double thrust_min_m_s2 = 0.5;
  double thrust_max_m_s2 = 7.0;   // ~75 % of 8 K_T Omega_max^2 / m: leaves torque margin
  double roll_max_rad = 0.3;
  double pitch_max_rad = 0.3;
  double droll_max_rad = 0.05;    // per prediction step (paper Eq. 5)
  double dpitch_max_rad = 0.05;   // per prediction step (paper Eq. 6)
};

// Per-solve data: initial state, reference and the previously applied input.
// Reference of prediction step k (time t_k = k dt): p_C + v_C min(t_k, v_duration_s),
// velocity v_C while t_k < v_duration_s and zero after (a ramp that stops).
struct NmpcReference {
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();  // position reference (frame C)
  Eigen::Vector3d v_C = Eigen::Vector3d::Zero();  // velocity reference; p_ref moves with it
  double v_duration_s = 1e9;                      // how long the reference moves
};

class NmpcProblem : public PanocProblem {
 public:
  NmpcProblem(const NmpcModelConfig& model, const NmpcWeights& weights,
              const NmpcBounds& bounds);

  void setData(const NmpcState& x0, const NmpcReference& ref, const NmpcInput& u_prev);
  // Same with a reference state per prediction step: refs[k], k = 0..N (refs[0] unused).
  // Throws std::invalid_argument if refs.size() != N + 1.
  void setData(const NmpcState& x0, const std::vector<NmpcState>& refs, const NmpcInput& u_prev);
  // Augmented-Lagrangian data for the rate constraints: multipliers y (2N) and penalty c.
  void setLagrangian(const Eigen::VectorXd& y, double penalty);

  int dimension() const override { return 3 * model_.horizon; }
  double cost(const Eigen::VectorXd& z) override;
  double costAndGradient(const Eigen::VectorXd& z, Eigen::VectorXd& grad) override;
  void project(Eigen::VectorXd& z) const override { box_.project(z); }

  // The NMPC cost without the constraint term (what Ipopt minimises in the tests).
  double trackingCost(const Eigen::VectorXd& z);
  // Rate-constraint values F(z) (2N, [dphi_0, dtheta_0, dphi_1, ...]) and their
  // distance to the allowed interval.
  void rateDeltas(const Eigen::VectorXd& z, Eigen::VectorXd& delta) const;
  double rateViolation(const Eigen::VectorXd& z) const;  // max distance, rad
  // Predicted states x_1 ... x_N for inputs z.
  void rollout(const Eigen::VectorXd& z, std::vector<NmpcState>& states) const;

  const NmpcModelConfig& model() const { return model_; }
  const NmpcWeights& weights() const { return weights_; }
  const NmpcBounds& bounds() const { return bounds_; }
  const NmpcState& x0() const { return x0_; }
  const NmpcReference& reference() const { return ref_; }
  const NmpcInput& uPrev() const { return u_prev_; }
  // Reference state of prediction step k (1..N).
  const NmpcState& referenceState(int k) const { return refs_[static_cast<size_t>(k)]; }
  const std::vector<NmpcState>& referenceTrajectory() const { return refs_; }

 private:
  double evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* grad, bool with_constraint);

  NmpcModelConfig model_;
  NmpcWeights weights_;
  NmpcBounds bounds_;
  Box box_;
  NmpcState x0_ = NmpcState::Zero();
  NmpcReference ref_;
  NmpcInput u_prev_ = NmpcInput::Zero();
  Eigen::VectorXd y_;
  double penalty_ = 0.0;
  std::vector<NmpcState> refs_;  // reference of steps 0 ... N
  std::vector<NmpcState> xs_;  // x_0 ... x_N of the last evaluation (no allocation per call)
};

}  // namespace mcq::control
