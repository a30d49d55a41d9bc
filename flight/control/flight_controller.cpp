#include "control/flight_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mcq::control {

namespace {
FlightControllerConfig propagate(FlightControllerConfig c) {
  if (!(c.nmpc_period_s > 0.0)) throw ControlConfigError("FlightControllerConfig.nmpc_period_s: must be > 0");
  if (!(c.max_speed_m_s > 0.0)) throw ControlConfigError("FlightControllerConfig.max_speed_m_s: must be > 0");
  if (!(c.max_accel_m_s2 > 0.0)) throw ControlConfigError("FlightControllerConfig.max_accel_m_s2: must be > 0");
  if (!(c.vehicle.mass_kg > 0.0)) throw ControlConfigError("FlightControllerConfig.vehicle.mass_kg: must be > 0");
  c.attitude.vehicle = c.vehicle;
  c.nmpc.model.gravity_m_s2 = c.vehicle.gravity_m_s2;
  return c;
}
}  // namespace

FlightControllerConfig makeFlightControllerConfig(const VehicleConfig& vehicle) {
  FlightControllerConfig c;
  c.vehicle = vehicle;
  const double drag = vehicle.linear_drag_N_per_m_s / vehicle.mass_kg;
  c.nmpc.model.drag_1_s = Eigen::Vector3d::Constant(drag);
  return propagate(c);
}

FlightController::FlightController(FlightControllerConfig config)
    : config_(propagate(std::move(config))),
      nmpc_(config_.nmpc),
      attitude_(config_.attitude),
      mixer_(MixerConfig{config_.vehicle}),
      yaw_(config_.yaw),
      refs_(static_cast<size_t>(config_.nmpc.model.horizon) + 1, NmpcState::Zero()) {
  reset();
}

void FlightController::setMaxSpeed(double max_speed_m_s) {
  if (!(max_speed_m_s > 0.0) || !std::isfinite(max_speed_m_s)) {
    throw ControlConfigError("FlightController::setMaxSpeed: max_speed_m_s must be > 0, got " +
                             std::to_string(max_speed_m_s));
  }
  config_.max_speed_m_s = max_speed_m_s;
}

void FlightController::reset() {
  nmpc_.resetWarmStart();
  attitude_.reset();
  u_applied_ = NmpcInput(config_.vehicle.gravity_m_s2, 0.0, 0.0);
  setpoint_ = AttitudeSetpoint{};
  setpoint_.thrust_m_s2 = u_applied_(0);
  integral_offset_W_.setZero();
  last_result_ = NmpcResult{};
  started_ = false;
}

void FlightController::runNmpc(const Input& in) {
  const Eigen::Vector3d euler = eulerFromQuaternion(in.q_WB);
  // Yaw-compensated frame C: world axes rotated by the current yaw.
  const Eigen::Matrix3d r_wc =
      Eigen::AngleAxisd(euler(2), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Integral of the position error (offset-free tracking under model mismatch).
  const Eigen::Vector3d err = in.p_ref_W - in.p_W;
  // Gated to near-hover at a static reference, so steps and trajectories do not wind it up.
  if (err.norm() < config_.integral_zone_m && in.v_W.norm() < config_.integral_max_speed_m_s &&
      in.v_ref_W.norm() < 1e-6) {
    const double lim = config_.integral_limit_m;
    integral_offset_W_ = (integral_offset_W_ + config_.position_integral_gain_1_s *
                                                   config_.nmpc_period_s * err)
                             .cwiseMax(-Eigen::Vector3d::Constant(lim))
                             .cwiseMin(Eigen::Vector3d::Constant(lim));
  }
  const Eigen::Vector3d dp = err + integral_offset_W_;
  const double vmax = config_.max_speed_m_s;
  const double dist = dp.norm();
  const bool moving_ref = in.v_ref_W.norm() > 1e-6;
  const bool profile = dist > 1e-3 && (!moving_ref || dist > vmax * config_.carrot_lookahead_s);
  NmpcState x0;
  x0.segment<3>(0).setZero();  // positions relative to the vehicle (well-conditioned)
  x0.segment<3>(3) = r_wc.transpose() * in.v_W;
  x0(6) = euler(0);
  x0(7) = euler(1);
  // The paper's reference is x_ref = [p_ref, 0, 0, 0, 0, 0] (Sec. 6.1.2, the APF's
  // output): a position at rest. Here each prediction step gets its own
  // reference with a velocity: a speed profile to the target, or p_ref + v_ref t.
  if (profile) {
    // Speed profile along the straight line to the target, from the current speed along
    // it: dv limited by max_accel dt, v <= min(max_speed, sqrt(2 a (dist - s))).
    const Eigen::Vector3d dir_C = r_wc.transpose() * (dp / dist);
    const double dt = config_.nmpc.model.dt_s;
    const double a = config_.max_accel_m_s2;
    double s = 0.0;
    double v = std::clamp(x0.segment<3>(3).dot(dir_C), 0.0, vmax);
    for (size_t k = 0; k < refs_.size(); ++k) {
      NmpcState& r = refs_[k];
      r.setZero();
      r.segment<3>(0) = dir_C * s;
      r.segment<3>(3) = dir_C * v;
      const double v_goal = std::min(vmax, std::sqrt(2.0 * a * std::max(0.0, dist - s)));
      v = std::clamp(v_goal, v - a * dt, v + a * dt);
      v = std::max(0.0, v);
      s = s + v * dt;
      if (s >= dist) {
        s = dist;
        v = 0.0;
      }
    }
    last_result_ = nmpc_.solve(x0, refs_, u_applied_);
  } else {
    Eigen::Vector3d v_ref = in.v_ref_W;
    if (v_ref.norm() > vmax) v_ref *= vmax / v_ref.norm();  // speed limit
    NmpcReference ref;
    ref.p_C = r_wc.transpose() * dp;
    ref.v_C = r_wc.transpose() * v_ref;
    last_result_ = nmpc_.solve(x0, ref, u_applied_);
  }
  u_applied_ = last_result_.u0;
  setpoint_.thrust_m_s2 = u_applied_(0);
  setpoint_.roll_rad = u_applied_(1);
  setpoint_.pitch_rad = u_applied_(2);
}

namespace {
void check(bool ok, const char* field) {
  if (!ok) throw ControlInputError(std::string("FlightController::Input.") + field + " is not finite");
}
}  // namespace

std::array<double, 8> FlightController::update(const Input& in) {
  check(std::isfinite(in.t_s), "t_s");
  check(in.p_W.allFinite(), "p_W");
  check(in.v_W.allFinite(), "v_W");
  check(in.q_WB.coeffs().allFinite() && in.q_WB.norm() > 0.5, "q_WB");
  check(in.w_B.allFinite(), "w_B");
  check(in.p_ref_W.allFinite(), "p_ref_W");
  check(in.v_ref_W.allFinite(), "v_ref_W");
  check(std::isfinite(in.yaw_ref_rad), "yaw_ref_rad");
  if (started_ && in.t_s < t_last_s_) {
    throw ControlInputError("FlightController::Input.t_s went backwards (" +
                            std::to_string(in.t_s) + " < " + std::to_string(t_last_s_) + ")");
  }
  double dt = 0.0;
  if (!started_) {
    yaw_.reset(eulerFromQuaternion(in.q_WB)(2));
    t_next_nmpc_s_ = in.t_s;
    started_ = true;
  } else {
    dt = in.t_s - t_last_s_;
  }
  t_last_s_ = in.t_s;
  // 1e-9 s slack: t_s built by repeated addition of 5 ms must still hit every 10th call.
  if (in.t_s + 1e-9 >= t_next_nmpc_s_) {
    runNmpc(in);
    t_next_nmpc_s_ += config_.nmpc_period_s;
    if (t_next_nmpc_s_ < in.t_s) t_next_nmpc_s_ = in.t_s + config_.nmpc_period_s;  // gap
  }
  const YawSetpoint ys = yaw_.update(in.yaw_ref_rad, dt);
  setpoint_.yaw_rad = ys.yaw_rad;
  setpoint_.yaw_rate_rad_s = ys.yaw_rate_rad_s;
  wrench_ = attitude_.update(setpoint_, in.q_WB, in.w_B, dt);
  mix_ = mixer_.mix(wrench_);
  return mix_.omega_rad_s;
}

}  // namespace mcq::control
