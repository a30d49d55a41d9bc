#pragma once
// Reactive 3D artificial potential field (paper Sec. "Collision avoidance";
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
};

struct PotentialFieldOutput {
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();  // p + F
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  // F after saturation/normalisation
  Eigen::Vector3d repulsive_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d attractive_W = Eigen::Vector3d::Zero();
  int points_used = 0;
};

class PotentialField {
 public:
  explicit PotentialField(PotentialFieldConfig config = {});
  void reset();
  // points_rel_W: lidar points relative to the vehicle, world-aligned axes.
  PotentialFieldOutput update(const Eigen::Vector3d& p_W, const Eigen::Vector3d& waypoint_W,
                              const std::vector<Eigen::Vector3f>& points_rel_W, double dt_s);
  // F_r = sum_{|rho| <= r_F} L (1 - |rho|/r_F)^2 (-rho/|rho|) (paper, Sec. Collision avoidance).
  Eigen::Vector3d repulsiveForce(const std::vector<Eigen::Vector3f>& points_rel_W,
                                 int* used = nullptr) const;

 private:
  PotentialFieldConfig config_;
  Eigen::Vector3d force_prev_ = Eigen::Vector3d::Zero();
  bool has_prev_ = false;
};

}  // namespace mcq::control
