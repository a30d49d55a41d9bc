#include "control/panoc.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::control {

Panoc::Panoc(PanocConfig config) : config_(std::move(config)) {}

void Panoc::resize(int n) {
  if (n == n_) return;
  n_ = n;
  for (Eigen::VectorXd* v : {&grad_, &u_half_, &fpr_, &u_prev_, &fpr_prev_, &d_, &u_new_,
                             &grad_new_, &u_half_new_, &fpr_new_, &s_, &y_, &tmp_}) {
    v->setZero(n);
  }
  const int m = std::max(1, config_.lbfgs_memory);
  lbfgs_s_.setZero(n, m);
  lbfgs_y_.setZero(n, m);
  lbfgs_rho_.setZero(m);
  alpha_.setZero(m);
  lbfgsReset();
}

void Panoc::lbfgsPush(const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
  const double sy = s.dot(y);
  // Curvature safeguard (CBFGS): skip pairs that would break positive definiteness.
  if (!(sy > config_.lbfgs_sy_epsilon * s.squaredNorm())) return;
  const int m = static_cast<int>(lbfgs_rho_.size());
  lbfgs_s_.col(lbfgs_head_) = s;
  lbfgs_y_.col(lbfgs_head_) = y;
  lbfgs_rho_(lbfgs_head_) = 1.0 / sy;
  lbfgs_head_ = (lbfgs_head_ + 1) % m;
  lbfgs_count_ = std::min(lbfgs_count_ + 1, m);
}

// Two-loop recursion: d = H q with H the L-BFGS inverse-Hessian estimate of the
// fixed-point residual map (Stella et al. 2017, Alg. 2 direction).
void Panoc::lbfgsApply(const Eigen::VectorXd& q_in, Eigen::VectorXd& d) {
  d = q_in;
  if (lbfgs_count_ == 0) return;
  const int m = static_cast<int>(lbfgs_rho_.size());
  for (int j = 0; j < lbfgs_count_; ++j) {  // newest to oldest
    const int i = (lbfgs_head_ - 1 - j + m) % m;
    alpha_(i) = lbfgs_rho_(i) * lbfgs_s_.col(i).dot(d);
    d.noalias() -= alpha_(i) * lbfgs_y_.col(i);
  }
  const int newest = (lbfgs_head_ - 1 + m) % m;
  const double h0 = 1.0 / (lbfgs_rho_(newest) * lbfgs_y_.col(newest).squaredNorm());
  d *= h0;  // H0 = s'y / y'y
  for (int j = lbfgs_count_ - 1; j >= 0; --j) {  // oldest to newest
    const int i = (lbfgs_head_ - 1 - j + m) % m;
    const double beta = lbfgs_rho_(i) * lbfgs_y_.col(i).dot(d);
    d.noalias() += (alpha_(i) - beta) * lbfgs_s_.col(i);
  }
}

void Panoc::halfStep(PanocProblem& p, const Eigen::VectorXd& u, const Eigen::VectorXd& grad,
                     double gamma, Eigen::VectorXd& u_half, Eigen::VectorXd& fpr) const {
  u_half = u - gamma * grad;  // forward (gradient) step
  p.project(u_half);          // backward (proximal = projection) step
  fpr = u - u_half;           // fixed-point residual (times gamma)
}

PanocStatus Panoc::solve(PanocProblem& p, Eigen::VectorXd& u, double deadline_s) {
  PanocStatus st;
  resize(p.dimension());
  lbfgsReset();
  p.project(u);

  // Initial local Lipschitz estimate of grad f by one finite-difference probe
  // (OpEn estimate_local_lipschitz); only at start-up, never for the gradient itself.
  double f = p.costAndGradient(u, grad_);
  for (int i = 0; i < n_; ++i) {
    s_(i) = std::max(config_.lipschitz_delta, config_.lipschitz_epsilon * std::abs(u(i)));
  }
  u_new_ = u + s_;
  p.costAndGradient(u_new_, grad_new_);
  double lip = (grad_new_ - grad_).norm() / s_.norm();
  if (!std::isfinite(lip)) lip = 1.0;
  lip = std::max(lip, 1e-8);  // a (locally) linear cost gives 0: keep gamma finite
  double gamma = config_.gamma_l_coeff / lip;
  double sigma = (1.0 - config_.gamma_l_coeff) / (4.0 * gamma);  // OpEn line-search sigma

  halfStep(p, u, grad_, gamma, u_half_, fpr_);
  const bool timed = static_cast<bool>(config_.now_s) && std::isfinite(deadline_s);

  bool skip_push = true;
  for (int k = 0; k < config_.max_iterations; ++k) {
    // Lipschitz update: backtrack until the quadratic upper bound holds at u_half
    // (f(u_half) <= f(u) - <grad, fpr> + L/2 ||fpr||^2); halving gamma resets L-BFGS.
    double f_half = p.cost(u_half_);
    for (int b = 0; b < 30; ++b) {
      const double bound = f - grad_.dot(fpr_) +
                           (config_.gamma_l_coeff / (2.0 * gamma)) * fpr_.squaredNorm() +
                           1e-6 * std::abs(f);
      if (f_half <= bound) break;
      lip *= 2.0;
      gamma *= 0.5;
      sigma *= 2.0;
      lbfgsReset();
      skip_push = true;  // fpr_prev was computed with the old gamma
      halfStep(p, u, grad_, gamma, u_half_, fpr_);
      f_half = p.cost(u_half_);
    }

    st.iterations = k;
    st.residual = fpr_.lpNorm<Eigen::Infinity>() / gamma;
    st.cost = f_half;
    st.lipschitz = lip;
    if (st.residual <= config_.tolerance) {
      st.converged = true;
      u = u_half_;
      return st;
    }
    if (timed && config_.now_s() >= deadline_s) {
      st.time_capped = true;
      u = u_half_;  // FBE decreases monotonically: the current half step is the best iterate
      return st;
    }

    // Forward-backward envelope at u (paper: Stella et al. Eq. 8 with g = indicator).
    const double fbe = f - grad_.dot(fpr_) + fpr_.squaredNorm() / (2.0 * gamma);

    // L-BFGS on the residual map: s = u_k - u_{k-1}, y = fpr_k - fpr_{k-1}.
    if (!skip_push) {
      s_ = u - u_prev_;
      y_ = fpr_ - fpr_prev_;
      lbfgsPush(s_, y_);
    }
    skip_push = false;
    lbfgsApply(fpr_, d_);  // Newton-like step is -d

    // Line search on the FBE: u_new = u - (1 - tau) fpr - tau d; tau = 0 is the plain
    // projected-gradient step, which decreases the FBE by at least sigma ||fpr||^2.
    double tau = 1.0;
    double f_new = 0.0;
    const double threshold = fbe - sigma * fpr_.squaredNorm();
    for (int ls = 0; ls <= config_.max_line_search; ++ls) {
      if (ls == config_.max_line_search) tau = 0.0;
      u_new_ = u - (1.0 - tau) * fpr_ - tau * d_;
      f_new = p.costAndGradient(u_new_, grad_new_);
      ++st.gradient_evaluations;
      halfStep(p, u_new_, grad_new_, gamma, u_half_new_, fpr_new_);
      const double fbe_new =
          f_new - grad_new_.dot(fpr_new_) + fpr_new_.squaredNorm() / (2.0 * gamma);
      if (fbe_new <= threshold || tau == 0.0) {
        if (ls == 0) ++st.lbfgs_accepted;
        break;
      }
      tau *= 0.5;
    }
    u_prev_ = u;
    fpr_prev_ = fpr_;
    u = u_new_;
    f = f_new;
    grad_.swap(grad_new_);
    u_half_.swap(u_half_new_);
    fpr_.swap(fpr_new_);
  }
  st.iterations = config_.max_iterations;
  st.residual = fpr_.lpNorm<Eigen::Infinity>() / gamma;
  st.iteration_capped = true;
  st.cost = p.cost(u_half_);
  u = u_half_;
  return st;
}

}  // namespace mcq::control
