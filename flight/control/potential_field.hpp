#pragma once
// Reactive 3D artificial potential field (paper Sec. 6.1.2 "Collision avoidance";
// Lindqvist et al. 2021): shifts the position reference away from nearby lidar points.
#include <Eigen/Core>
#include <vector>

namespace mcq::control {

struct PotentialFieldConfig {
  double influence_radius_m = 3.0;    // r_F: points farther away are ignored
  // L. F_r is a sum over points, so its stiffness scales with the scan's point density:
  // 0.08 is tuned in closed loop for ~25 points/m^2 on a wall (stops 1.6 m short of it;
  // 0.03 lets the vehicle through, >= 0.2 oscillates). Scale L ~ 1/density.
  double repulsive_gain = 0.08;
  double max_repulsive_m = 3.0;       // saturation of |F_r|
  double max_attractive_m = 2.0;      // saturation of |F_a|
  double max_rate_m_s = 4.0;          // saturation of |dF/dt|
  double step_m = 1.0;                // normalised |F| (shorter only near the waypoint)
  double min_point_range_m = 0.05;    // closer points are treated as self-returns
  // holdEquilibrium: stop when |p - hold - F_r(p)| <= this (m), or after max_iterations.
  double hold_tolerance_m = 1e-3;
  int hold_max_iterations = 20;
};

struct PotentialFieldOutput {
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();  // p + F
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  // F after saturation/normalisation
  Eigen::Vector3d repulsive_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d attractive_W = Eigen::Vector3d::Zero();
  int points_used = 0;
};

// Where a hold settles under the APF: p* = hold + F_r(p*), the point at which
// the reference p_ref = hold + F_r(p) (the paper's p_ref = F + p with
// F = F_a + F_r and F_a = hold - p, un-normalised near the hold) stops moving.
// It is the minimum near the hold of U(p) = |p - hold|^2 / 2 + sum_i Phi(|rho_i|),
// Phi(r) = L r_F / 3 (1 - r / r_F)^3, whose -gradient is F_r.
struct HoldEquilibrium {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();          // p*
  // p* - hold (saturated at max_repulsive_m): F_r(p*) along the directions p* was
  // moved in (where U is convex), 0 along the others.
  Eigen::Vector3d repulsive_W = Eigen::Vector3d::Zero();
  int points_used = 0;                                     // points within r_F of p*
  int iterations = 0;
  bool converged = false;  // |p* - hold - F_r(p*)| <= tolerance along those directions
};

class PotentialField {
 public:
  explicit PotentialField(PotentialFieldConfig config = {});
  void reset();
  // points_rel_W: lidar points relative to the vehicle, world-aligned axes.
  PotentialFieldOutput update(const Eigen::Vector3d& p_W, const Eigen::Vector3d& waypoint_W,
                              const std::vector<Eigen::Vector3f>& points_rel_W, double dt_s);
  // The same with F_r given (e.g. a hold's F_r(p*), holdEquilibrium) instead
  // of F_r at p_W: F = F_a + F_r, then the same saturation and normalisation.
  PotentialFieldOutput update(const Eigen::Vector3d& p_W, const Eigen::Vector3d& waypoint_W,
                              const Eigen::Vector3d& repulsive_W, int points_used, double dt_s);
  // p* for a hold at hold_W; points_rel_hold: lidar points relative to hold_W
  // (world-aligned axes). Newton's method on U (Hessian I - dF_r/dp) with a
  // backtracking line search, moving only along the Hessian's eigen-directions
  // with eigenvalue >= 1/2 (potential_field.cpp says why).
  // start_offset: where the search starts, relative to hold_W (the last scan's
  // p* - hold: near a finite obstacle U can have more than one minimum, and
  // the hold should not jump between them from scan to scan).
  HoldEquilibrium holdEquilibrium(const Eigen::Vector3d& hold_W,
                                  const std::vector<Eigen::Vector3f>& points_rel_hold,
                                  const Eigen::Vector3d& start_offset = Eigen::Vector3d::Zero()) const;
  // F_r = sum_{|rho| <= r_F} L (1 - |rho|/r_F)^2 (-rho/|rho|) (paper Sec. 6.1.2
  // "Collision avoidance", in-line formula).
  Eigen::Vector3d repulsiveForce(const std::vector<Eigen::Vector3f>& points_rel_W,
                                 int* used = nullptr) const;

 private:
  PotentialFieldConfig config_;
  Eigen::Vector3d force_prev_ = Eigen::Vector3d::Zero();
  bool has_prev_ = false;
};

}  // namespace mcq::control
