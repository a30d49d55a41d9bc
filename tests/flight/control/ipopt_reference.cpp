#include "ipopt_reference.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace mcq::control::reference {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class NmpcTnlp : public Ipopt::TNLP {
 public:
  NmpcTnlp(const NmpcProblem& p, const Eigen::VectorXd& z_init) : p_(p), z_init_(z_init) {
    n_ = p.model().horizon;
    nu_ = 3 * n_;
    nv_ = nu_ + 8 * n_;
    ng_ = 8 * n_ + 2 * n_;
    buildJacobian();
    buildHessian();
  }

  IpoptResult result;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nv_;
    m = ng_;
    nnz_jac = static_cast<Index>(jr_.size());
    nnz_h = static_cast<Index>(hr_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    const NmpcBounds& b = p_.bounds();
    for (int k = 0; k < n_; ++k) {
      xl[3 * k] = b.thrust_min_m_s2;
      xu[3 * k] = b.thrust_max_m_s2;
      xl[3 * k + 1] = -b.roll_max_rad;
      xu[3 * k + 1] = b.roll_max_rad;
      xl[3 * k + 2] = -b.pitch_max_rad;
      xu[3 * k + 2] = b.pitch_max_rad;
    }
    for (int i = nu_; i < nv_; ++i) {
      xl[i] = -1e19;
      xu[i] = 1e19;
    }
    for (int i = 0; i < 8 * n_; ++i) gl[i] = gu[i] = 0.0;
    for (int k = 0; k < n_; ++k) {
      for (int a = 0; a < 2; ++a) {
        const double m = a == 0 ? b.droll_max_rad : b.dpitch_max_rad;
        const double off = k == 0 ? p_.uPrev()(1 + a) : 0.0;  // k = 0: g = u_0 (a constant u_prev)
        gl[8 * n_ + 2 * k + a] = off - m;
        gu[8 * n_ + 2 * k + a] = off + m;
      }
    }
    return true;
  }

  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    Eigen::VectorXd z = z_init_;
    if (z.size() != nu_) {
      z.resize(nu_);
      for (int k = 0; k < n_; ++k) z.segment<3>(3 * k) << p_.model().gravity_m_s2, 0, 0;
    }
    NmpcState xk = p_.x0();
    for (int k = 0; k < n_; ++k) {
      for (int j = 0; j < 3; ++j) x[3 * k + j] = z(3 * k + j);
      xk = predictStep(p_.model(), xk, z.segment<3>(3 * k));
      for (int j = 0; j < 8; ++j) x[nu_ + 8 * k + j] = xk(j);
    }
    return true;
  }

  // ---- objective: same tracking cost as NmpcProblem::trackingCost ----
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = 0.0;
    const NmpcState& wx = p_.weights().state;
    const NmpcInput& wu = p_.weights().input;
    const NmpcInput& wdu = p_.weights().input_rate;
    const double g = p_.model().gravity_m_s2;
    for (int k = 0; k < n_; ++k) {
      const NmpcState r = p_.referenceState(k + 1);
      const double ws = (k + 1 == n_) ? p_.weights().terminal_factor : 1.0;
      for (int j = 0; j < 8; ++j) {
        const double e = x[xi(k + 1, j)] - r(j);
        f += ws * wx(j) * e * e;
      }
      for (int j = 0; j < 3; ++j) {
        const double ur = j == 0 ? g : 0.0;
        const double prev = k == 0 ? p_.uPrev()(j) : x[3 * (k - 1) + j];
        f += wu(j) * (x[3 * k + j] - ur) * (x[3 * k + j] - ur);
        f += wdu(j) * (x[3 * k + j] - prev) * (x[3 * k + j] - prev);
      }
    }
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* gr) override {
    for (int i = 0; i < n; ++i) gr[i] = 0.0;
    const NmpcState& wx = p_.weights().state;
    const NmpcInput& wu = p_.weights().input;
    const NmpcInput& wdu = p_.weights().input_rate;
    const double g = p_.model().gravity_m_s2;
    for (int k = 0; k < n_; ++k) {
      const NmpcState r = p_.referenceState(k + 1);
      const double ws = (k + 1 == n_) ? p_.weights().terminal_factor : 1.0;
      for (int j = 0; j < 8; ++j) gr[xi(k + 1, j)] += 2.0 * ws * wx(j) * (x[xi(k + 1, j)] - r(j));
      for (int j = 0; j < 3; ++j) {
        const double ur = j == 0 ? g : 0.0;
        const double prev = k == 0 ? p_.uPrev()(j) : x[3 * (k - 1) + j];
        gr[3 * k + j] += 2.0 * wu(j) * (x[3 * k + j] - ur);
        const double d = 2.0 * wdu(j) * (x[3 * k + j] - prev);
        gr[3 * k + j] += d;
        if (k > 0) gr[3 * (k - 1) + j] -= d;
      }
    }
    return true;
  }

  // ---- constraints: x_{k+1} - zeta(x_k, u_k) = 0 and rate rows ----
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    for (int k = 0; k < n_; ++k) {
      const NmpcState xk = state(x, k);
      NmpcInput uk(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
      const NmpcState f = zeta(xk, uk);
      for (int j = 0; j < 8; ++j) g[8 * k + j] = x[xi(k + 1, j)] - f(j);
      for (int a = 0; a < 2; ++a) {
        g[8 * n_ + 2 * k + a] = x[3 * k + 1 + a] - (k == 0 ? 0.0 : x[3 * (k - 1) + 1 + a]);
      }
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* ir, Index* jc,
                  Number* val) override {
    if (val == nullptr) {
      for (size_t i = 0; i < jr_.size(); ++i) {
        ir[i] = jr_[i];
        jc[i] = jc_[i];
      }
      return true;
    }
    const NmpcModelConfig& m = p_.model();
    const double dt = m.dt_s;
    size_t e = 0;
    for (int k = 0; k < n_; ++k) {
      const NmpcState xk = state(x, k);
      const double T = x[3 * k];
      const double cf = std::cos(xk(6)), sf = std::sin(xk(6));
      const double ct = std::cos(xk(7)), stt = std::sin(xk(7));
      for (int j = 0; j < 8; ++j) val[e++] = 1.0;  // d/dx_{k+1}
      if (k >= 1) {
        for (int i = 0; i < 3; ++i) {
          val[e++] = -1.0;  // dp/dp
          val[e++] = -dt;   // dp/dv
        }
        const double dphi[3] = {-stt * sf, -cf, -ct * sf};
        const double dth[3] = {ct * cf, 0.0, -stt * cf};
        for (int i = 0; i < 3; ++i) {
          val[e++] = -(1.0 - dt * m.drag_1_s(i));
          val[e++] = -dt * T * dphi[i];
          val[e++] = -dt * T * dth[i];
        }
        val[e++] = -(1.0 - dt / m.tau_roll_s);
        val[e++] = -(1.0 - dt / m.tau_pitch_s);
      }
      const double a[3] = {stt * cf, -sf, ct * cf};
      for (int i = 0; i < 3; ++i) val[e++] = -dt * a[i];
      val[e++] = -dt * m.gain_roll / m.tau_roll_s;
      val[e++] = -dt * m.gain_pitch / m.tau_pitch_s;
    }
    for (int k = 0; k < n_; ++k) {
      for (int a = 0; a < 2; ++a) {
        val[e++] = 1.0;
        if (k > 0) val[e++] = -1.0;
      }
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda,
              bool, Index, Index* ir, Index* jc, Number* val) override {
    if (val == nullptr) {
      for (size_t i = 0; i < hr_.size(); ++i) {
        ir[i] = hr_[i];
        jc[i] = hc_[i];
      }
      return true;
    }
    for (size_t i = 0; i < hr_.size(); ++i) val[i] = 0.0;
    const NmpcState& wx = p_.weights().state;
    const NmpcInput& wu = p_.weights().input;
    const NmpcInput& wdu = p_.weights().input_rate;
    for (int k = 0; k < n_; ++k) {
      const double ws = (k + 1 == n_) ? p_.weights().terminal_factor : 1.0;
      for (int j = 0; j < 8; ++j) val[h(xi(k + 1, j), xi(k + 1, j))] += obj_factor * 2 * ws * wx(j);
      for (int j = 0; j < 3; ++j) {
        const int i = 3 * k + j;
        val[h(i, i)] += obj_factor * 2 * (wu(j) + wdu(j));
        if (k > 0) {
          val[h(i - 3, i - 3)] += obj_factor * 2 * wdu(j);
          val[h(i, i - 3)] -= obj_factor * 2 * wdu(j);
        }
      }
    }
    // Constraint curvature: g_v = ... - dt T a(phi, theta) for k >= 1.
    const double dt = p_.model().dt_s;
    for (int k = 1; k < n_; ++k) {
      const double T = x[3 * k];
      const double ph = x[xi(k, 6)], th = x[xi(k, 7)];
      const double cf = std::cos(ph), sf = std::sin(ph), ct = std::cos(th), stt = std::sin(th);
      const double l0 = -dt * lambda[8 * k + 3], l1 = -dt * lambda[8 * k + 4],
                   l2 = -dt * lambda[8 * k + 5];
      const double d_phi = l0 * (-stt * sf) + l1 * (-cf) + l2 * (-ct * sf);
      const double d_th = l0 * (ct * cf) + l2 * (-stt * cf);
      const double d_pp = T * (l0 * (-stt * cf) + l1 * sf + l2 * (-ct * cf));
      const double d_pt = T * (l0 * (-ct * sf) + l2 * (stt * sf));
      const double d_tt = T * (l0 * (-stt * cf) + l2 * (-ct * cf));
      const int it = 3 * k, ip = xi(k, 6), ith = xi(k, 7);
      val[h(ip, it)] += d_phi;
      val[h(ith, it)] += d_th;
      val[h(ip, ip)] += d_pp;
      val[h(ith, ip)] += d_pt;
      val[h(ith, ith)] += d_tt;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result.z.resize(nu_);
    for (int i = 0; i < nu_; ++i) result.z(i) = x[i];
    result.cost = obj;
    result.success = status == Ipopt::SUCCESS;
  }

 private:
  int xi(int k, int j) const { return nu_ + 8 * (k - 1) + j; }  // x_k, k = 1..N
  NmpcState state(const Number* x, int k) const {
    if (k == 0) return p_.x0();
    NmpcState s;
    for (int j = 0; j < 8; ++j) s(j) = x[xi(k, j)];
    return s;
  }
  // Euler step of paper Eq. 4, written out again (independent of predictStep).
  NmpcState zeta(const NmpcState& x, const NmpcInput& u) const {
    const NmpcModelConfig& m = p_.model();
    NmpcState n;
    const double cf = std::cos(x(6)), sf = std::sin(x(6)), ct = std::cos(x(7)),
                 st = std::sin(x(7));
    for (int i = 0; i < 3; ++i) n(i) = x(i) + m.dt_s * x(3 + i);
    n(3) = x(3) + m.dt_s * (u(0) * st * cf - m.drag_1_s(0) * x(3));
    n(4) = x(4) + m.dt_s * (-u(0) * sf - m.drag_1_s(1) * x(4));
    n(5) = x(5) + m.dt_s * (u(0) * ct * cf - m.gravity_m_s2 - m.drag_1_s(2) * x(5));
    n(6) = x(6) + m.dt_s / m.tau_roll_s * (m.gain_roll * u(1) - x(6));
    n(7) = x(7) + m.dt_s / m.tau_pitch_s * (m.gain_pitch * u(2) - x(7));
    return n;
  }
  void addJ(int r, int c) {
    jr_.push_back(r);
    jc_.push_back(c);
  }
  void buildJacobian() {
    for (int k = 0; k < n_; ++k) {
      const int r = 8 * k;
      for (int j = 0; j < 8; ++j) addJ(r + j, xi(k + 1, j));
      if (k >= 1) {
        for (int i = 0; i < 3; ++i) {
          addJ(r + i, xi(k, i));
          addJ(r + i, xi(k, 3 + i));
        }
        for (int i = 0; i < 3; ++i) {
          addJ(r + 3 + i, xi(k, 3 + i));
          addJ(r + 3 + i, xi(k, 6));
          addJ(r + 3 + i, xi(k, 7));
        }
        addJ(r + 6, xi(k, 6));
        addJ(r + 7, xi(k, 7));
      }
      for (int i = 0; i < 3; ++i) addJ(r + 3 + i, 3 * k);
      addJ(r + 6, 3 * k + 1);
      addJ(r + 7, 3 * k + 2);
    }
    for (int k = 0; k < n_; ++k) {
      for (int a = 0; a < 2; ++a) {
        addJ(8 * n_ + 2 * k + a, 3 * k + 1 + a);
        if (k > 0) addJ(8 * n_ + 2 * k + a, 3 * (k - 1) + 1 + a);
      }
    }
  }
  void addH(int r, int c) {
    if (r < c) std::swap(r, c);
    if (hmap_.count({r, c})) return;
    hmap_[{r, c}] = static_cast<int>(hr_.size());
    hr_.push_back(r);
    hc_.push_back(c);
  }
  int h(int r, int c) const {
    if (r < c) std::swap(r, c);
    return hmap_.at({r, c});
  }
  void buildHessian() {
    for (int i = 0; i < nv_; ++i) addH(i, i);
    for (int k = 1; k < n_; ++k) {
      for (int j = 0; j < 3; ++j) addH(3 * k + j, 3 * (k - 1) + j);
      addH(xi(k, 6), 3 * k);
      addH(xi(k, 7), 3 * k);
      addH(xi(k, 7), xi(k, 6));
    }
  }

  const NmpcProblem& p_;
  Eigen::VectorXd z_init_;
  int n_, nu_, nv_, ng_;
  std::vector<Index> jr_, jc_, hr_, hc_;
  std::map<std::pair<int, int>, int> hmap_;
};

}  // namespace

IpoptResult solveWithIpopt(const NmpcProblem& problem, const Eigen::VectorXd& z_init,
                           double tol) {
  Ipopt::SmartPtr<NmpcTnlp> nlp = new NmpcTnlp(problem, z_init);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tol);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetIntegerValue("max_iter", 500);
  app->Initialize();
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  IpoptResult r = nlp->result;
  r.status = static_cast<int>(st);
  r.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : -1;
  return r;
}

}  // namespace mcq::control::reference
