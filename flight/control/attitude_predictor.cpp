#include "control/attitude_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "control/errors.hpp"

namespace mcq::control {

namespace {
void checkPositive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw ControlConfigError(std::string("AttitudePredictorConfig.") + field + ": must be > 0 and finite, got " +
                             std::to_string(v));
}
void checkFinite(const Eigen::Ref<const Eigen::VectorXd>& v, const char* field) {
  if (!v.allFinite()) throw ControlInputError(std::string("AttitudePredictor: ") + field + " is not finite");
}
void checkFinite(double v, const char* field) {
  if (!std::isfinite(v)) throw ControlInputError(std::string("AttitudePredictor: ") + field + " is not finite");
}
// exp of a rotation vector, as a quaternion.
Eigen::Quaterniond expRotation(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, phi / a));
}
}  // namespace

AttitudePredictor::AttitudePredictor(const Config& config) : config_(config) {
  const VehicleConfig& v = config.vehicle;
  checkPositive(v.mass_kg, "vehicle.mass_kg");
  checkPositive(v.arm_length_m, "vehicle.arm_length_m");
  checkPositive(v.thrust_coeff_N_s2, "vehicle.thrust_coeff_N_s2");
  checkPositive(v.drag_torque_coeff_Nm_s2, "vehicle.drag_torque_coeff_Nm_s2");
  checkPositive(v.inertia_kg_m2.minCoeff(), "vehicle.inertia_kg_m2 (smallest)");
  checkPositive(v.motor_tau_s, "vehicle.motor_tau_s");
  checkPositive(v.gravity_m_s2, "vehicle.gravity_m_s2");
  checkPositive(config.max_substep_s, "max_substep_s");
  if (!(v.rotor_inertia_kg_m2 >= 0.0) || !std::isfinite(v.rotor_inertia_kg_m2))
    throw ControlConfigError("AttitudePredictorConfig.vehicle.rotor_inertia_kg_m2: must be >= 0 and finite");
  if (!(v.linear_drag_N_per_m_s >= 0.0) || !std::isfinite(v.linear_drag_N_per_m_s))
    throw ControlConfigError("AttitudePredictorConfig.vehicle.linear_drag_N_per_m_s: must be >= 0 and finite");
  if (!(config.observer_bandwidth_rad_s >= 0.0) || !std::isfinite(config.observer_bandwidth_rad_s))
    throw ControlConfigError("AttitudePredictorConfig.observer_bandwidth_rad_s: must be >= 0 and finite");
  if (!(config.bias_time_s >= 0.0) || !std::isfinite(config.bias_time_s))
    throw ControlConfigError("AttitudePredictorConfig.bias_time_s: must be >= 0 and finite");
  checkPositive(config.max_bias_rad_s2, "max_bias_rad_s2");
  if (!(v.omega_max_rad_s > v.omega_min_rad_s) || !(v.omega_min_rad_s >= 0.0))
    throw ControlConfigError("AttitudePredictorConfig.vehicle.omega_min/max_rad_s: need 0 <= min < max");
  J_ = v.inertia_kg_m2;
  J_inv_ = J_.cwiseInverse();
  const AllocationMatrix a = allocationMatrix(v);
  for (int i = 0; i < 8; ++i) spin_[static_cast<std::size_t>(i)] = -a(3, i) / v.drag_torque_coeff_Nm_s2;
}

// Right-hand side of the rigid body for given rotor speeds and accelerations
// (the header's equations; q' is returned in q's coefficients).
AttitudePredictor::Body AttitudePredictor::derivative(const Body& b, const std::array<double, 8>& om,
                                                      const std::array<double, 8>& om_dot) const {
  const VehicleConfig& v = config_.vehicle;
  const double kt = v.thrust_coeff_N_s2, d = v.arm_length_m, kd = v.drag_torque_coeff_Nm_s2;
  double w2[8];
  for (int i = 0; i < 8; ++i) w2[i] = om[static_cast<std::size_t>(i)] * om[static_cast<std::size_t>(i)];
  // paper Eq. 1: rotors (1,2) at -x, (3,4) at +y, (5,6) at +x, (7,8) at -y.
  const double thrust = kt * (w2[0] + w2[1] + w2[2] + w2[3] + w2[4] + w2[5] + w2[6] + w2[7]);
  Eigen::Vector3d tau(d * kt * (w2[2] + w2[3] - w2[6] - w2[7]), d * kt * (w2[0] + w2[1] - w2[4] - w2[5]), 0.0);
  double h_z = 0.0;
  for (std::size_t i = 0; i < 8; ++i) {
    tau.z() -= spin_[i] * (kd * w2[i] + v.rotor_inertia_kg_m2 * om_dot[i]);
    h_z += spin_[i] * v.rotor_inertia_kg_m2 * om[i];
  }
  const Eigen::Vector3d H = J_.cwiseProduct(b.w) + Eigen::Vector3d(0.0, 0.0, h_z);
  Body db;
  db.w = J_inv_.cwiseProduct(tau - b.w.cross(H)) + bias_B_;
  const Eigen::Quaterniond qn = b.q.normalized();
  const Eigen::Quaterniond qw(0.0, b.w.x(), b.w.y(), b.w.z());
  const Eigen::Quaterniond qd = qn * qw;
  db.q = Eigen::Quaterniond(0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z());
  db.v = qn * Eigen::Vector3d(0.0, 0.0, thrust / v.mass_kg) - (v.linear_drag_N_per_m_s / v.mass_kg) * b.v -
         Eigen::Vector3d(0.0, 0.0, v.gravity_m_s2);
  return db;
}

// One RK4 step of length h with the held command; the motors follow their
// exact first-order response inside it.
void AttitudePredictor::step(double h) {
  const double tau_m = config_.vehicle.motor_tau_s;
  std::array<double, 8> om[3], om_dot[3];  // at 0, h/2, h
  for (int k = 0; k < 3; ++k) {
    const double e = std::exp(-0.5 * h * k / tau_m);
    for (std::size_t i = 0; i < 8; ++i) {
      const double dev = omega_[i] - cmd_[i];
      om[k][i] = cmd_[i] + dev * e;
      om_dot[k][i] = -dev * e / tau_m;
    }
  }
  const auto add = [](const Body& b, const Body& d, double s) {
    Body r;
    r.q = Eigen::Quaterniond(b.q.coeffs() + s * d.q.coeffs());
    r.w = b.w + s * d.w;
    r.v = b.v + s * d.v;
    return r;
  };
  const Body k1 = derivative(body_, om[0], om_dot[0]);
  const Body k2 = derivative(add(body_, k1, 0.5 * h), om[1], om_dot[1]);
  const Body k3 = derivative(add(body_, k2, 0.5 * h), om[1], om_dot[1]);
  const Body k4 = derivative(add(body_, k3, h), om[2], om_dot[2]);
  body_.q = Eigen::Quaterniond(body_.q.coeffs() +
                               (h / 6.0) * (k1.q.coeffs() + 2.0 * k2.q.coeffs() + 2.0 * k3.q.coeffs() + k4.q.coeffs()));
  body_.q.normalize();
  body_.w += (h / 6.0) * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w);
  body_.v += (h / 6.0) * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
  omega_ = om[2];
}

void AttitudePredictor::advanceTo(double t_s) {
  if (!have_command_ || !have_imu_) {
    t_s_ = std::max(t_s_, t_s);
    return;
  }
  while (t_s - t_s_ > 1e-12) {
    const double h = std::min(config_.max_substep_s, t_s - t_s_);
    step(h);
    t_s_ += h;
  }
}

bool AttitudePredictor::onImu(const ImuReading& imu) {
  checkFinite(imu.t_s, "imu.t_s");
  checkFinite(imu.q_WB.coeffs(), "imu.q_WB");
  checkFinite(imu.w_B, "imu.w_B");
  if ((have_imu_ || have_command_) && imu.t_s < t_s_) return false;
  const bool learn = valid() && config_.bias_time_s > 0.0 && imu.t_s > imu_t_s_ && imu.t_s - imu_t_s_ <= 0.05 &&
                     t_s_ >= imu_t_s_;
  advanceTo(imu.t_s);  // the motors' state moves on with the commands
  if (learn) {
    // The model carried the last sample's rate to now: what it missed.
    const Eigen::Vector3d r = imu.w_B - body_.w;
    const double lim = config_.max_bias_rad_s2;
    bias_B_ = (bias_B_ + r / config_.bias_time_s).cwiseMax(-lim).cwiseMin(lim);
  }
  t_s_ = imu.t_s;
  body_.q = imu.q_WB.normalized();
  body_.w = imu.w_B;
  imu_t_s_ = imu.t_s;
  have_imu_ = true;
  return true;
}

bool AttitudePredictor::onFix(const NavigationFix& fix) {
  checkFinite(fix.t_s, "fix.t_s");
  checkFinite(fix.v_W, "fix.v_W");
  if (fix.t_s < t_s_ || (have_fix_ && fix.t_s <= fix_t_s_)) return false;
  advanceTo(fix.t_s);
  const double dt = have_fix_ ? std::min(fix.t_s - fix_t_s_, 0.05) : 0.0;
  const bool predicting = valid() && fix.t_s > imu_t_s_;
  if (!predicting || !have_fix_) {
    body_.v = fix.v_W;
  } else if (config_.observer_bandwidth_rad_s > 0.0) {
    const double a = config_.observer_bandwidth_rad_s;
    const VehicleConfig& v = config_.vehicle;
    double w2 = 0.0;
    for (double om : omega_) w2 += om * om;
    // A = T/m, at least half of g so a near-idle thrust does not blow the gains up.
    const double accel = std::max(v.thrust_coeff_N_s2 * w2 / v.mass_kg, 0.5 * v.gravity_m_s2);
    const Eigen::Vector3d e = fix.v_W - body_.v;
    const Eigen::Vector3d tilt_dir = Eigen::Vector3d::UnitZ().cross(e);
    const Eigen::Vector3d dphi_W = (3.0 * a * a / accel) * dt * tilt_dir;
    body_.v += 3.0 * a * dt * e;
    body_.q = (expRotation(dphi_W) * body_.q).normalized();
    body_.w += body_.q.conjugate() * ((a * a * a / accel) * dt * tilt_dir);
    tilt_corrected_rad_ += dphi_W.norm();
  }
  fix_t_s_ = fix.t_s;
  have_fix_ = true;
  t_s_ = fix.t_s;
  return true;
}

bool AttitudePredictor::onCommand(double t_s, const std::array<double, 8>& cmd) {
  checkFinite(t_s, "command t_s");
  for (double c : cmd) checkFinite(c, "omega_cmd_rad_s");
  if ((have_imu_ || have_command_) && t_s < t_s_) return false;
  advanceTo(t_s);
  t_s_ = t_s;
  const VehicleConfig& v = config_.vehicle;
  for (std::size_t i = 0; i < 8; ++i) cmd_[i] = std::clamp(cmd[i], v.omega_min_rad_s, v.omega_max_rad_s);
  if (!have_command_) omega_ = cmd_;  // the first command: taken as reached
  have_command_ = true;
  return true;
}

AttitudePrediction AttitudePredictor::predict(double t_s) {
  checkFinite(t_s, "t_s");
  if (t_s > t_s_) {
    advanceTo(t_s);
    t_s_ = t_s;
  }
  AttitudePrediction p;
  p.t_s = t_s_;
  p.q_WB = body_.q;
  p.w_B = body_.w;
  p.v_W = body_.v;
  p.since_imu_s = t_s_ - imu_t_s_;
  p.predicted = p.since_imu_s > 0.0;
  return p;
}

}  // namespace mcq::control
