#include "control/inertial_navigator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "control/errors.hpp"

namespace mcq::control {

namespace {
void checkPositive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw ControlConfigError(std::string("InertialNavigatorConfig.") + field + ": must be > 0 and finite, got " +
                             std::to_string(v));
}
}  // namespace

InertialNavigator::InertialNavigator(const Config& config) : config_(config) {
  checkPositive(config.gravity_m_s2, "gravity_m_s2");
  checkPositive(config.fix_deadline_s, "fix_deadline_s");
  checkPositive(config.blend_time_s, "blend_time_s");
  checkPositive(config.max_imu_gap_s, "max_imu_gap_s");
}

void InertialNavigator::propagate(const Eigen::Vector3d& a_W, double dt_s) {
  if (dt_s <= 0.0) return;
  const Eigen::Vector3d v0 = v_W_;
  v_W_ += a_W * dt_s;
  p_W_ += 0.5 * (v0 + v_W_) * dt_s;  // exact for the step's constant mean acceleration
}

double InertialNavigator::blendWeight() const {
  if (!blending_) return 0.0;
  return std::clamp(1.0 - (imu_.t_s - blend_t0_s_) / config_.blend_time_s, 0.0, 1.0);
}

// Takes the fix and carries it to the newest IMU time with that sample's
// acceleration. After a loss the state flown so far minus the new one is kept
// as an offset that fades out: no jump.
void InertialNavigator::anchor(const NavigationFix& fix) {
  const bool was_dead_reckoned = valid_ && imu_.t_s - fix_t_s_ > config_.fix_deadline_s;
  const double w = blendWeight();
  const Eigen::Vector3d p_flown = p_W_ + w * off_p_, v_flown = v_W_ + w * off_v_;
  const bool had_state = valid_;
  p_W_ = fix.p_W;
  v_W_ = fix.v_W;
  propagate(a_W_, imu_.t_s - fix.t_s);
  fix_t_s_ = fix.t_s;
  valid_ = true;
  // A fade already running keeps its offset and clock: fixes during it do not
  // restart it.
  if (had_state && was_dead_reckoned) {
    off_p_ = p_flown - p_W_;
    off_v_ = v_flown - v_W_;
    blend_t0_s_ = imu_.t_s;
    blending_ = true;
  } else if (w <= 0.0) {
    blending_ = false;
  }
}

bool InertialNavigator::onFix(const NavigationFix& fix) {
  const double newest = fix_pending_ ? pending_.t_s : fix_t_s_;
  if ((valid_ || fix_pending_) && fix.t_s <= newest) {
    ++ignored_fixes_;
    return false;
  }
  if (!have_imu_ || fix.t_s > imu_.t_s) {  // wait for the IMU sample that reaches it
    pending_ = fix;
    fix_pending_ = true;
    return true;
  }
  if (imu_.t_s - fix.t_s > config_.fix_deadline_s) {  // never fly on old data
    ++ignored_fixes_;
    return false;
  }
  fix_pending_ = false;
  anchor(fix);
  return true;
}

bool InertialNavigator::onImu(const ImuReading& imu) {
  if (have_imu_ && imu.t_s <= imu_.t_s) return false;
  const double dt = have_imu_ ? imu.t_s - imu_.t_s : 0.0;
  const Eigen::Vector3d a_W = imu.q_WB * imu.f_B + Eigen::Vector3d(0.0, 0.0, -config_.gravity_m_s2);
  if (have_imu_ && dt > config_.max_imu_gap_s) valid_ = false;  // nothing to integrate across the gap
  if (valid_) {
    // The part of the step before a pending fix is spent on the old state;
    // anchoring then restarts from the fix at its own time.
    propagate(a_W, dt);
  }
  imu_ = imu;
  a_W_ = a_W;
  have_imu_ = true;
  if (fix_pending_ && pending_.t_s <= imu_.t_s) {
    fix_pending_ = false;
    if (imu_.t_s - pending_.t_s <= config_.fix_deadline_s) anchor(pending_);
    else ++ignored_fixes_;
  }
  return true;
}

NavigationState InertialNavigator::state() const {
  NavigationState s;
  s.t_s = imu_.t_s;
  const double w = blendWeight();
  s.p_W = p_W_ + w * off_p_;
  s.v_W = v_W_ + w * off_v_;
  s.q_WB = imu_.q_WB;
  s.w_B = imu_.w_B;
  s.fix_age_s = imu_.t_s - fix_t_s_;
  s.dead_reckoned = s.fix_age_s > config_.fix_deadline_s;
  return s;
}

}  // namespace mcq::control
