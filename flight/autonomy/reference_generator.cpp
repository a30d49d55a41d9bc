#include "autonomy/reference_generator.hpp"

#include "autonomy/flight_stack.hpp"

namespace mcq::autonomy {

ReferenceGenerator::ReferenceGenerator(const ReferenceGeneratorConfig& config) : config_(config), apf_(config.apf) {}

void ReferenceGenerator::onScan(const std::vector<Eigen::Vector3f>& points_W, const Eigen::Vector3d& origin_W,
                                const Eigen::Vector3d* p_W) {
  // The APF only needs the points near the vehicle: crop once per scan (10 Hz)
  // instead of walking 28,800 points at the control rate.
  points_W_.clear();
  ++scan_seq_;
  // The lidar's offset from the body origin, if rho is taken from the lidar (the paper's).
  sensor_W_ = config_.from_sensor && p_W ? Eigen::Vector3d(origin_W - *p_W) : Eigen::Vector3d::Zero();
  const float r2 = static_cast<float>(config_.crop_m * config_.crop_m);
  const Eigen::Vector3f o = origin_W.cast<float>();
  for (const auto& p : points_W)
    if ((p - o).squaredNorm() <= r2) points_W_.push_back(p);
}

Reference ReferenceGenerator::reference(const ReferenceRequest& rq, const VehicleEstimate& est, double dt_s) {
  if (!rq.avoid) return {rq.p_W, rq.v_W, rq.yaw_rad};
  // Reactive avoidance reacts to the scan in hand: once scans stop (older
  // than scan_timeout_s, the scans-lost failsafe's own test) the cloud is
  // dropped. A held cloud only fed the vehicle's own motion back: in a 3 m
  // tube both walls sit just inside the 3 m influence radius, their
  // repulsion cancels at the centre but its gradient is about 3.6 m per m, so
  // the scans-lost hold (p_ref = hold + F_r(p)) swung +-0.3 m at 0.6 Hz
  // (test_integration_bad_samples ScansLostHoldThenLandInPlace).
  if (!rq.scans_fresh && !points_W_.empty()) {
    points_W_.clear();
    ++scan_seq_;
  }
  if (!rq.on_path && config_.hold_at_equilibrium) return {holdReference(est, rq.hold_W, dt_s), rq.v_W, rq.yaw_rad};
  // On a path F_r stays at the vehicle (the paper's form; what this leaves is
  // in docs/control.md, "Loop gain").
  rel_.resize(points_W_.size());
  const Eigen::Vector3f p = (est.p_W + sensor_W_).cast<float>();
  for (std::size_t i = 0; i < points_W_.size(); ++i) rel_[i] = points_W_[i] - p;
  return {apf_.update(est.p_W, rq.p_W, rel_, dt_s).p_ref_W, rq.v_W, rq.yaw_rad};
}

// A hold (Paused, Failsafe, stop-and-plan, no path): F = F_a + F_r with F_r
// at the hold's equilibrium p* = hold + F_r(p*) (PotentialField::holdEquilibrium),
// not at the vehicle. With F_r(p) the reference hold + F_r(p) moved with the
// vehicle by dF_r/dp, several times 1 between two walls within r_F
// (docs/control.md, "Loop gain"): off the axis of the 6 m wide tube the hold
// swung +-0.27 m at 0.3 Hz. p* does not depend on where the vehicle is; it
// changes with a new scan (an obstacle appears) or a new hold point.
Eigen::Vector3d ReferenceGenerator::holdReference(const VehicleEstimate& est, const Eigen::Vector3d& hold_W,
                                                  double dt_s) {
  const bool same_hold = hold_for_W_ == hold_W;
  if (hold_seq_ != scan_seq_ || !same_hold) {
    rel_.resize(points_W_.size());
    const Eigen::Vector3d hold_sensor_W = hold_W + sensor_W_;  // the body origin or the lidar
    const Eigen::Vector3f h = hold_sensor_W.cast<float>();
    for (std::size_t i = 0; i < points_W_.size(); ++i) rel_[i] = points_W_[i] - h;
    // The same hold: start from the last scan's p* (stay in the same minimum of U).
    hold_ = apf_.holdEquilibrium(hold_sensor_W, rel_, same_hold ? hold_.repulsive_W : Eigen::Vector3d::Zero());
    hold_seq_ = scan_seq_;
    hold_for_W_ = hold_W;
  }
  return apf_.update(est.p_W, hold_W, hold_.repulsive_W, hold_.points_used, dt_s).p_ref_W;
}

}  // namespace mcq::autonomy
