#include "control/nmpc_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mcq::control {

NmpcProblem::NmpcProblem(const NmpcModelConfig& model, const NmpcWeights& weights,
                         const NmpcBounds& bounds)
    : model_(model), weights_(weights), bounds_(bounds) {
  const int n = model_.horizon;
  box_.lower.resize(3 * n);
  box_.upper.resize(3 * n);
  // u_min <= u_{k+i|k} <= u_max (paper Sec. 6.1.1, before Eqs. 5-6).
  for (int k = 0; k < n; ++k) {
    box_.lower.segment<3>(3 * k) << bounds_.thrust_min_m_s2, -bounds_.roll_max_rad,
        -bounds_.pitch_max_rad;
    box_.upper.segment<3>(3 * k) << bounds_.thrust_max_m_s2, bounds_.roll_max_rad,
        bounds_.pitch_max_rad;
  }
  y_.setZero(2 * n);
  xs_.resize(static_cast<size_t>(n) + 1);
  refs_.assign(static_cast<size_t>(n) + 1, NmpcState::Zero());
}

void NmpcProblem::setData(const NmpcState& x0, const NmpcReference& ref,
                          const NmpcInput& u_prev) {
  x0_ = x0;
  ref_ = ref;
  u_prev_ = u_prev;
  for (int k = 0; k <= model_.horizon; ++k) {
    NmpcState& r = refs_[static_cast<size_t>(k)];
    r.setZero();
    const double t = k * model_.dt_s;
    r.segment<3>(0) = ref_.p_C + ref_.v_C * std::min(t, ref_.v_duration_s);
    if (t < ref_.v_duration_s) r.segment<3>(3) = ref_.v_C;
  }
}

void NmpcProblem::setData(const NmpcState& x0, const std::vector<NmpcState>& refs,
                          const NmpcInput& u_prev) {
  if (refs.size() != refs_.size()) {
    throw std::invalid_argument("NmpcProblem::setData: reference trajectory has " +
                                std::to_string(refs.size()) + " states, expected horizon + 1 = " +
                                std::to_string(refs_.size()));
  }
  x0_ = x0;
  ref_ = NmpcReference{refs.back().head<3>(), Eigen::Vector3d::Zero(), 1e9};
  u_prev_ = u_prev;
  refs_ = refs;
}

void NmpcProblem::setLagrangian(const Eigen::VectorXd& y, double penalty) {
  y_ = y;
  penalty_ = penalty;
}

void NmpcProblem::rateDeltas(const Eigen::VectorXd& z, Eigen::VectorXd& delta) const {
  const int n = model_.horizon;
  delta.resize(2 * n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d prev =
        k == 0 ? Eigen::Vector2d(u_prev_.tail<2>()) : Eigen::Vector2d(z.segment<2>(3 * (k - 1) + 1));
    delta.segment<2>(2 * k) = z.segment<2>(3 * k + 1) - prev;  // paper Eqs. 5-6
  }
}

double NmpcProblem::rateViolation(const Eigen::VectorXd& z) const {
  double worst = 0.0;  // no temporary: called once per outer iteration of every solve
  for (int k = 0; k < model_.horizon; ++k) {
    for (int a = 0; a < 2; ++a) {
      const double prev = k == 0 ? u_prev_(1 + a) : z(3 * (k - 1) + 1 + a);
      const double m = a == 0 ? bounds_.droll_max_rad : bounds_.dpitch_max_rad;
      worst = std::max(worst, std::abs(z(3 * k + 1 + a) - prev) - m);
    }
  }
  return worst;
}

void NmpcProblem::rollout(const Eigen::VectorXd& z, std::vector<NmpcState>& states) const {
  states.resize(static_cast<size_t>(model_.horizon));
  NmpcState x = x0_;
  for (int k = 0; k < model_.horizon; ++k) {
    x = predictStep(model_, x, z.segment<3>(3 * k));
    states[static_cast<size_t>(k)] = x;
  }
}

double NmpcProblem::cost(const Eigen::VectorXd& z) { return evaluate(z, nullptr, true); }

double NmpcProblem::costAndGradient(const Eigen::VectorXd& z, Eigen::VectorXd& grad) {
  return evaluate(z, &grad, true);
}

double NmpcProblem::trackingCost(const Eigen::VectorXd& z) {
  return evaluate(z, nullptr, false);
}

double NmpcProblem::evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* grad,
                             bool with_constraint) {
  const int n = model_.horizon;
  const double dt = model_.dt_s;
  const NmpcInput u_ref(model_.gravity_m_s2, 0.0, 0.0);  // hover input
  const NmpcState& wx = weights_.state;
  const NmpcInput& wu = weights_.input;
  const NmpcInput& wdu = weights_.input_rate;

  // Forward pass (single shooting). The paper's NMPC cost C (Sec. 6.1.1,
  // unnumbered): state, input and input-rate terms; here summed over the N
  // predicted states x_1..x_N, the last one weighed by terminal_factor.
  double j = 0.0;
  xs_[0] = x0_;
  for (int k = 0; k < n; ++k) {
    const NmpcInput uk = z.segment<3>(3 * k);
    const NmpcInput ukm = k == 0 ? u_prev_ : NmpcInput(z.segment<3>(3 * (k - 1)));
    xs_[static_cast<size_t>(k) + 1] = predictStep(model_, xs_[static_cast<size_t>(k)], uk);
    const NmpcState ex = xs_[static_cast<size_t>(k) + 1] - referenceState(k + 1);
    const double wscale = (k + 1 == n) ? weights_.terminal_factor : 1.0;
    j += wscale * ex.dot(wx.cwiseProduct(ex));              // state cost
    j += (uk - u_ref).dot(wu.cwiseProduct(uk - u_ref));    // input cost
    j += (uk - ukm).dot(wdu.cwiseProduct(uk - ukm));       // input-rate cost
  }
  // Augmented Lagrangian of the rate constraints (paper Eqs. 5-6; OpEn ALM):
  // (c/2) dist^2(F(z) + y/c, [-dmax, dmax]).
  const bool al = with_constraint && penalty_ > 0.0;
  if (al) {
    for (int k = 0; k < n; ++k) {
      for (int a = 0; a < 2; ++a) {
        const double prev = k == 0 ? u_prev_(1 + a) : z(3 * (k - 1) + 1 + a);
        const double m = a == 0 ? bounds_.droll_max_rad : bounds_.dpitch_max_rad;
        const double w = z(3 * k + 1 + a) - prev + y_(2 * k + a) / penalty_;
        const double dist = w - std::clamp(w, -m, m);
        j += 0.5 * penalty_ * dist * dist;
      }
    }
  }
  if (grad == nullptr) return j;

  // Backward (adjoint) pass: lambda_k = dJ/dx_k.
  Eigen::VectorXd& g = *grad;
  NmpcState lam = 2.0 * weights_.terminal_factor *
                  wx.cwiseProduct(xs_[static_cast<size_t>(n)] - referenceState(n));
  for (int k = n - 1; k >= 0; --k) {
    const NmpcState& x = xs_[static_cast<size_t>(k)];
    const NmpcInput uk = z.segment<3>(3 * k);
    const NmpcInput ukm = k == 0 ? u_prev_ : NmpcInput(z.segment<3>(3 * (k - 1)));
    const double cphi = std::cos(x(6)), sphi = std::sin(x(6));
    const double cth = std::cos(x(7)), sth = std::sin(x(7));
    const Eigen::Vector3d lv = lam.segment<3>(3);
    // du: B_k' lambda_{k+1} + direct input and input-rate terms
    NmpcInput gu;
    gu(0) = dt * (lv(0) * sth * cphi - lv(1) * sphi + lv(2) * cth * cphi);
    gu(1) = dt * model_.gain_roll / model_.tau_roll_s * lam(6);
    gu(2) = dt * model_.gain_pitch / model_.tau_pitch_s * lam(7);
    gu += 2.0 * wu.cwiseProduct(uk - u_ref) + 2.0 * wdu.cwiseProduct(uk - ukm);
    if (k + 1 < n) {
      const NmpcInput ukp = z.segment<3>(3 * (k + 1));
      gu -= 2.0 * wdu.cwiseProduct(ukp - uk);
    }
    g.segment<3>(3 * k) = gu;
    if (k == 0) break;
    // dx: A_k' lambda_{k+1} + state cost at x_k
    NmpcState ln;
    ln.segment<3>(0) = lam.segment<3>(0);
    for (int i = 0; i < 3; ++i) {
      ln(3 + i) = dt * lam(i) + (1.0 - dt * model_.drag_1_s(i)) * lv(i);
    }
    ln(6) = dt * uk(0) * (-lv(0) * sth * sphi - lv(1) * cphi - lv(2) * cth * sphi) +
            (1.0 - dt / model_.tau_roll_s) * lam(6);
    ln(7) = dt * uk(0) * (lv(0) * cth * cphi - lv(2) * sth * cphi) +
            (1.0 - dt / model_.tau_pitch_s) * lam(7);
    ln += 2.0 * wx.cwiseProduct(x - referenceState(k));
    lam = ln;
  }
  if (al) {
    for (int k = 0; k < n; ++k) {
      for (int a = 0; a < 2; ++a) {
        const int idx = 3 * k + 1 + a;
        const double prev = k == 0 ? u_prev_(1 + a) : z(idx - 3);
        const double m = a == 0 ? bounds_.droll_max_rad : bounds_.dpitch_max_rad;
        const double w = z(idx) - prev + y_(2 * k + a) / penalty_;
        const double gd = penalty_ * (w - std::clamp(w, -m, m));
        g(idx) += gd;
        if (k > 0) g(idx - 3) -= gd;
      }
    }
  }
  return j;
}

}  // namespace mcq::control
