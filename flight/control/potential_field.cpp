#include "control/potential_field.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace mcq::control {

namespace {
Eigen::Vector3d saturate(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm && n > 0.0 ? Eigen::Vector3d(v * (max_norm / n)) : v;
}
}  // namespace

PotentialField::PotentialField(PotentialFieldConfig config) : config_(config) {}

void PotentialField::reset() {
  force_prev_.setZero();
  has_prev_ = false;
}

Eigen::Vector3d PotentialField::repulsiveForce(const std::vector<Eigen::Vector3f>& pts,
                                               int* used) const {
  // A linear scan: a 10 Hz scan of ~10^4 points costs ~10 us here, cheaper than a kd-tree build.
  const double rf = config_.influence_radius_m;
  const float rf2 = static_cast<float>(rf * rf);
  const float rmin2 = static_cast<float>(config_.min_point_range_m * config_.min_point_range_m);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int count = 0;
  for (const Eigen::Vector3f& rho : pts) {
    const float r2 = rho.squaredNorm();
    if (r2 > rf2 || r2 < rmin2 || !std::isfinite(r2)) continue;
    const double r = std::sqrt(static_cast<double>(r2));
    const double k = 1.0 - r / rf;
    f -= config_.repulsive_gain * k * k * rho.cast<double>() / r;
    ++count;
  }
  if (used != nullptr) *used = count;
  return f;
}

namespace {
// U(x) = |x|^2 / 2 + sum Phi(|q_i - x|) for x = p - hold, its -gradient part F_r(x)
// and dF_r/dx (symmetric: F_r is a gradient). Per point, u = (x - q)/r (away from
// it), f(r) = L (1 - r/r_F)^2: F_r += f u, dF_r/dx += f'(r) u u^T + f/r (I - u u^T).
struct Potential {
  double U = 0.0;
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  int used = 0;
};
Potential potentialAt(const Eigen::Vector3d& x, const std::vector<Eigen::Vector3f>& q_rel,
                      const PotentialFieldConfig& c, bool with_jacobian) {
  Potential P;
  const double rf = c.influence_radius_m, L = c.repulsive_gain;
  const double rmin = c.min_point_range_m;
  double phi = 0.0;
  for (const Eigen::Vector3f& qf : q_rel) {
    const Eigen::Vector3d d = x - qf.cast<double>();
    const double r2 = d.squaredNorm();
    if (r2 > rf * rf || r2 < rmin * rmin || !std::isfinite(r2)) continue;
    const double r = std::sqrt(r2);
    const double k = 1.0 - r / rf;
    const Eigen::Vector3d u = d / r;
    phi += k * k * k;
    P.F += L * k * k * u;
    if (with_jacobian) {
      const double f = L * k * k, df = -2.0 * L * k / rf;
      P.J += (df - f / r) * (u * u.transpose());
      P.J.diagonal().array() += f / r;
    }
    ++P.used;
  }
  P.U = 0.5 * x.squaredNorm() + L * rf / 3.0 * phi;
  return P;
}
}  // namespace

HoldEquilibrium PotentialField::holdEquilibrium(const Eigen::Vector3d& hold_W,
                                                const std::vector<Eigen::Vector3f>& q_rel,
                                                const Eigen::Vector3d& start_offset) const {
  HoldEquilibrium h;
  Eigen::Vector3d x = start_offset.allFinite() ? start_offset : Eigen::Vector3d::Zero();
  Potential P = potentialAt(x, q_rel, config_, true);
  // Moved only along the directions in which U is clearly convex: the
  // eigenvalues of H = I - dF_r/dx above 1/2. Where the field fans out
  // (dF_r/dx eigenvalue j > 0: along a finite strip of points such as the
  // +-15 deg band a VLP-16 sees of a wall, beside a convex obstacle) p* - hold
  // is not moved: the band moves with the sensor, and an equilibrium that
  // follows a rigid shift of the cloud by j/(1 - j) would follow the vehicle
  // with a loop gain >= 1 for j >= 1/2 (it did: +-0.5 m vertically in 4-5 m
  // wide tubes). Between two walls j < 0 and the gain is |j|/(1 + |j|) < 1.
  const double min_curvature = 0.5;
  const double max_step = 0.25;  // m per Newton step: the field changes over r_F = 3 m
  auto reducedGradient = [&](const Eigen::Vector3d& g, const Eigen::Matrix3d& H, Eigen::Vector3d* step) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(H);
    Eigen::Vector3d gr = Eigen::Vector3d::Zero(), s = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const double lambda = es.eigenvalues()(i);
      if (lambda < min_curvature) continue;
      const Eigen::Vector3d v = es.eigenvectors().col(i);
      gr += v.dot(g) * v;
      s -= v.dot(g) / lambda * v;
    }
    if (step != nullptr) *step = s;
    return gr;
  };
  for (; h.iterations < config_.hold_max_iterations; ++h.iterations) {
    const Eigen::Vector3d g = x - P.F;  // grad U: zero at p* = hold + F_r(p*)
    const Eigen::Matrix3d H = Eigen::Matrix3d::Identity() - P.J;
    Eigen::Vector3d s;
    const Eigen::Vector3d gr = reducedGradient(g, H, &s);
    if (gr.norm() <= config_.hold_tolerance_m) {
      h.converged = true;
      break;
    }
    if (s.norm() > max_step) s *= max_step / s.norm();
    // Backtracking (Armijo) on U: s is a descent direction (g.s = -sum (v.g)^2 / lambda).
    double a = 1.0;
    Potential Pn;
    bool accepted = false;
    for (int k = 0; k < 12; ++k, a *= 0.5) {
      Pn = potentialAt(x + a * s, q_rel, config_, true);
      if (Pn.U <= P.U + 1e-4 * a * g.dot(s)) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;  // no decrease left at this resolution: x is as good as it gets
    x += a * s;
    P = Pn;
  }
  if (!h.converged)
    h.converged = reducedGradient(x - P.F, Eigen::Matrix3d::Identity() - P.J, nullptr).norm() <=
                  config_.hold_tolerance_m;
  h.repulsive_W = saturate(x, config_.max_repulsive_m);  // = F_r(p*) at convergence
  h.p_W = hold_W + h.repulsive_W;
  h.points_used = P.used;
  return h;
}

PotentialFieldOutput PotentialField::update(const Eigen::Vector3d& p_W,
                                            const Eigen::Vector3d& waypoint_W,
                                            const std::vector<Eigen::Vector3f>& pts,
                                            double dt_s) {
  int used = 0;
  const Eigen::Vector3d fr = repulsiveForce(pts, &used);
  return update(p_W, waypoint_W, fr, used, dt_s);
}

PotentialFieldOutput PotentialField::update(const Eigen::Vector3d& p_W,
                                            const Eigen::Vector3d& waypoint_W,
                                            const Eigen::Vector3d& repulsive_W, int points_used,
                                            double dt_s) {
  PotentialFieldOutput out;
  out.points_used = points_used;
  out.repulsive_W = saturate(repulsive_W, config_.max_repulsive_m);
  // F_a = w_1 - p (paper), saturated.
  const Eigen::Vector3d to_wp = waypoint_W - p_W;
  out.attractive_W = saturate(to_wp, config_.max_attractive_m);
  Eigen::Vector3d f = out.attractive_W + out.repulsive_W;
  // Rate-of-change saturation (stable, non-oscillatory references).
  if (has_prev_ && dt_s > 0.0) {
    f = force_prev_ + saturate(f - force_prev_, config_.max_rate_m_s * dt_s);
  }
  force_prev_ = f;
  has_prev_ = true;
  // Normalisation to a constant step length step_m whenever |F| >= step_m (the usual
  // case: F_a alone saturates at max_attractive_m > step_m). A smaller F is kept as is:
  // scaling it up too would make the reference chatter by +-step_m around the point
  // where attraction and repulsion balance (seen in closed loop in front of a wall).
  const double n = f.norm();
  out.force_W = n > config_.step_m ? Eigen::Vector3d(f * (config_.step_m / n)) : f;
  out.p_ref_W = p_W + out.force_W;  // p_ref = F + p (paper)
  return out;
}

}  // namespace mcq::control
