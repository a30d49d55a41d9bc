#pragma once
// The position reference the controller flies, from what the mission
// executive asks for: a reference given as is (a trajectory plan's
// manoeuvre, the take-off point, the landing descent) or a target to reach
// around the obstacles of the newest scan (the paper's APF: a carrot on the
// path, or a hold). Keeps the scan points near the vehicle and a hold's APF
// equilibrium between steps. Nothing here reads a clock.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "control/potential_field.hpp"

namespace mcq::autonomy {

struct VehicleEstimate;

struct Reference {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // feed-forward (trajectory plans), else zero
  double yaw_rad = 0.0;
};

// What the executive asks for at a step.
struct ReferenceRequest {
  bool avoid = true;            // false: `p_W`, `v_W` are flown as given
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // the given reference, or the target (carrot or hold)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  bool on_path = false;         // the target is a carrot on a path (else a hold at hold_W)
  Eigen::Vector3d hold_W = Eigen::Vector3d::Zero();
  bool scans_fresh = true;      // a scan came within the scans-lost timeout
};

struct ReferenceGeneratorConfig {
  control::PotentialFieldConfig apf;
  double crop_m = 4.0;              // scan points kept for the APF (around the sensor)
  bool hold_at_equilibrium = true;  // a hold's F_r at its equilibrium, not at the vehicle
  bool from_sensor = false;         // rho relative to the lidar, not the body origin
};

class ReferenceGenerator {
 public:
  explicit ReferenceGenerator(const ReferenceGeneratorConfig& config);

  // A scan in the world frame; `p_W` is the vehicle's position when it has
  // one (the lidar's offset from it, for from_sensor).
  void onScan(const std::vector<Eigen::Vector3f>& points_W, const Eigen::Vector3d& origin_W,
              const Eigen::Vector3d* p_W);
  void reset() { apf_.reset(); }
  Reference reference(const ReferenceRequest& request, const VehicleEstimate& est, double dt_s);

 private:
  Eigen::Vector3d holdReference(const VehicleEstimate& est, const Eigen::Vector3d& hold_W, double dt_s);

  ReferenceGeneratorConfig config_;
  control::PotentialField apf_;
  std::vector<Eigen::Vector3f> points_W_;  // near the sensor, world frame
  std::vector<Eigen::Vector3f> rel_;       // scratch: relative to the vehicle (or the hold)
  std::uint64_t scan_seq_ = 0;             // counts changes of points_W_
  Eigen::Vector3d sensor_W_ = Eigen::Vector3d::Zero();  // lidar origin - body origin, at the scan
  // The hold's APF equilibrium, for points_W_ at hold_seq_ and the hold at hold_for_W_.
  control::HoldEquilibrium hold_;
  std::uint64_t hold_seq_ = 0;
  Eigen::Vector3d hold_for_W_ = Eigen::Vector3d::Zero();
};

}  // namespace mcq::autonomy
