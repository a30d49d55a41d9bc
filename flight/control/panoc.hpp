#pragma once
// Generic PANOC (Stella et al. 2017; Sopasakis, Fresk, Patrinos 2020 -- Optimization
// Engine): minimise a smooth f(u) over a set U with a cheap projection, here a box.
// Forward-backward envelope + L-BFGS directions + line search on the envelope.
#include <Eigen/Core>
#include <functional>
#include <limits>

namespace mcq::control {

// A problem PANOC can solve: smooth cost with gradient and a projection onto U.
class PanocProblem {
 public:
  virtual ~PanocProblem() = default;
  virtual int dimension() const = 0;
  virtual double cost(const Eigen::VectorXd& u) = 0;
  // Returns f(u) and writes grad f(u) into grad (already sized).
  virtual double costAndGradient(const Eigen::VectorXd& u, Eigen::VectorXd& grad) = 0;
  virtual void project(Eigen::VectorXd& u) const = 0;
};

// Box U = {u : lower <= u <= upper}; shared helper for box-constrained problems.
struct Box {
  Eigen::VectorXd lower, upper;
  void project(Eigen::VectorXd& u) const { u = u.cwiseMax(lower).cwiseMin(upper); }
};

struct PanocConfig {
  int lbfgs_memory = 10;
  int max_iterations = 500;
  double tolerance = 1e-5;           // on ||u - u_half||_inf / gamma (gradient-like units)
  double gamma_l_coeff = 0.95;       // gamma = gamma_l_coeff / L (OpEn GAMMA_L_COEFF)
  double lipschitz_epsilon = 1e-6;   // relative FD step of the initial L estimate
  double lipschitz_delta = 1e-12;    // absolute FD step floor
  double lbfgs_sy_epsilon = 1e-10;   // curvature safeguard s'y > eps ||s||^2
  int max_line_search = 12;          // halvings of tau before falling back to tau = 0
  // Optional clock supplied by the process layer (the library never reads a clock).
  std::function<double()> now_s;
};

struct PanocStatus {
  int iterations = 0;
  double residual = std::numeric_limits<double>::infinity();  // ||u - u_half||_inf / gamma
  double cost = 0.0;
  double lipschitz = 0.0;
  int gradient_evaluations = 0;  // cost+gradient passes (line-search trials included)
  int lbfgs_accepted = 0;        // iterations whose full L-BFGS step (tau = 1) was accepted
  bool converged = false;
  bool time_capped = false;
  bool iteration_capped = false;
};

class Panoc {
 public:
  explicit Panoc(PanocConfig config = {});
  // u: warm start on input, solution (feasible half-step point) on output.
  // deadline_s: absolute time in config.now_s's clock; ignored without now_s.
  PanocStatus solve(PanocProblem& problem, Eigen::VectorXd& u,
                    double deadline_s = std::numeric_limits<double>::infinity());
  const PanocConfig& config() const { return config_; }
  PanocConfig& mutableConfig() { return config_; }

 private:
  void resize(int n);
  void lbfgsReset() { lbfgs_count_ = 0; lbfgs_head_ = 0; }
  void lbfgsPush(const Eigen::VectorXd& s, const Eigen::VectorXd& y);
  void lbfgsApply(const Eigen::VectorXd& q_in, Eigen::VectorXd& d);
  // Computes u_half = P(u - gamma grad), fpr = u - u_half.
  void halfStep(PanocProblem& p, const Eigen::VectorXd& u, const Eigen::VectorXd& grad,
                double gamma, Eigen::VectorXd& u_half, Eigen::VectorXd& fpr) const;

  PanocConfig config_;
  int n_ = -1;
  Eigen::VectorXd grad_, u_half_, fpr_, u_prev_, fpr_prev_, d_, u_new_, grad_new_,
      u_half_new_, fpr_new_, s_, y_, tmp_, alpha_;
  Eigen::MatrixXd lbfgs_s_, lbfgs_y_;
  Eigen::VectorXd lbfgs_rho_;
  int lbfgs_count_ = 0, lbfgs_head_ = 0;
};

}  // namespace mcq::control
