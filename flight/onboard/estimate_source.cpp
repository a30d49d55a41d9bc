#include "onboard/estimate_source.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace mcq::onboard {

namespace {
std::string fmt2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}
control::InertialNavigatorConfig withGravity(control::InertialNavigatorConfig n, const control::VehicleConfig& v) {
  n.gravity_m_s2 = v.gravity_m_s2;
  return n;
}
control::AttitudePredictorConfig withVehicle(control::AttitudePredictorConfig p, const control::VehicleConfig& v) {
  p.vehicle = v;
  return p;
}
}  // namespace

EstimateSource::EstimateSource(const EstimateSourceConfig& config, const control::VehicleConfig& vehicle,
                               PostEvent post)
    : config_(config),
      post_(std::move(post)),
      hover_rad_s_(std::sqrt(vehicle.mass_kg * vehicle.gravity_m_s2 / (8.0 * vehicle.thrust_coeff_N_s2))),
      nav_(withGravity(config.navigator, vehicle)),
      predictor_(withVehicle(config.predictor, vehicle)) {}

void EstimateSource::onImu(const control::ImuReading& imu) {
  const double prev_t_s = last_imu_.t_s;
  nav_.onImu(imu);
  last_imu_ = imu;
  have_imu_ = true;
  imu_failing_ = false;
  if (imu_lost_) {
    imu_lost_ = false;
    post_("imu_restored",
          "IMU samples back after " + fmt2(imu.t_s - prev_t_s) + " s: attitude and rate measured again", false);
  }
}

bool EstimateSource::onFix(const control::NavigationFix& fix) {
  // Never fly on old data: a fix older than the deadline at the IMU's time
  // is refused (the navigator keeps dead reckoning).
  if (!nav_.onFix(fix)) return false;
  last_fix_ = fix;
  have_fix_ = true;
  return true;
}

void EstimateSource::onCommand(double t_s, const Rotors& omega) {
  last_command_ = omega;
  predictor_.onCommand(t_s, omega);
}

const autonomy::VehicleEstimate& EstimateSource::measured() {
  const control::NavigationState n = nav_.state();
  est_.t_s = n.t_s;
  est_.p_W = n.p_W;
  est_.v_W = n.v_W;
  est_.q_WB = n.q_WB;
  est_.w_B = n.w_B;
  est_.dead_reckoned = n.dead_reckoned;
  est_.attitude_predicted = false;
  if (n.dead_reckoned && !estimate_lost_) {
    estimate_lost_ = true;
    dead_reckoning_since_t_s_ = n.t_s - n.fix_age_s;
    post_("estimate_lost", "no navigation fix for " + fmt2(n.fix_age_s) +
                               " s: attitude on the IMU, position and velocity by dead reckoning", true);
  } else if (!n.dead_reckoned && estimate_lost_) {
    estimate_lost_ = false;
    const Eigen::Vector3d c = nav_.lastCorrection_W();
    post_("estimate_restored", "navigation fix back after " + fmt2(n.t_s - dead_reckoning_since_t_s_) +
                                   " s: dead-reckoning error " + fmt2(c.norm()) + " m (" + fmt2(c.x()) + ", " +
                                   fmt2(c.y()) + ", " + fmt2(c.z()) + ") faded out over " +
                                   fmt2(nav_.config().blend_time_s) + " s",
          false);
  }
  // The predictor follows the measured attitude while there is one. A fix
  // newer than the sample (paced) waits: taken now it would look like a
  // prediction to correct.
  predictor_.onImu(last_imu_);
  if (have_fix_ && last_fix_.t_s <= last_imu_.t_s) predictor_.onFix(last_fix_);
  return est_;
}

// A step at t without a usable IMU sample: when there is something to
// predict from (an IMU sample and commands since) and a fresh fix, the state
// flown is the fix's position and velocity with the predicted attitude and
// rate, flagged attitude_predicted (the supervisor's failsafe: hold, then
// land in place).
bool EstimateSource::predict(double t_s, double since_imu_s) {
  if (!predictor_.valid() || !have_fix_ || !have_imu_) return false;
  const double fix_age = t_s - last_fix_.t_s;
  if (fix_age < -1e-9 || fix_age > nav_.config().fix_deadline_s) return false;
  predictor_.onFix(last_fix_);
  const control::AttitudePrediction pr = predictor_.predict(t_s);
  est_.t_s = t_s;
  est_.p_W = last_fix_.p_W;
  est_.v_W = last_fix_.v_W;
  est_.q_WB = pr.q_WB;
  est_.w_B = pr.w_B;
  est_.dead_reckoned = false;
  est_.attitude_predicted = true;
  if (since_imu_s >= config_.state_timeout_s && !imu_lost_) {
    imu_lost_ = true;
    post_("imu_lost", "no usable IMU sample for " + fmt2(since_imu_s) +
                          " s: flying on the attitude predicted from the vehicle model and the rotor commands, "
                          "tilt corrected by the navigation fixes' velocity",
          true);
  }
  ++steps_predicted_;
  return true;
}

// The last resort without an IMU (or without a state to dead-reckon from):
// the imu_lost event once, and all rotors a little below hover (off when not
// airborne).
Rotors EstimateSource::descent(double since_s, bool airborne) {
  if (!imu_lost_) {
    imu_lost_ = true;
    post_("imu_lost", "no usable IMU sample for " + fmt2(since_s) +
                          " s (or no state to dead-reckon from): open-loop descent, the last resort",
          true);
  }
  Rotors omega{};
  for (auto& w : omega) w = airborne ? config_.failsafe_descent_frac * hover_rad_s_ : 0.0;
  return omega;
}

// A step without a usable IMU sample cannot run the control loop, not even
// the attitude loop, unless the attitude can be predicted. Otherwise it is
// answered the way the simulator's zero-order hold answers it in real time:
// the last command stays, and once no good IMU sample has come for
// state_timeout_s, the last-resort descent. So a lockstep run neither stalls
// on a failed IMU nor flies differently from a real-time one.
std::optional<Rotors> EstimateSource::withoutImu(double t_s, bool airborne) {
  const double since = have_imu_ ? t_s - last_imu_.t_s : t_s;
  ++steps_without_imu_;
  if (predict(t_s, since)) return std::nullopt;
  if (since >= config_.state_timeout_s || !nav_.valid()) return descent(since, airborne);
  return last_command_;
}

bool EstimateSource::flyOnNewFix() {
  if (!have_imu_ || !have_fix_) return false;
  const double t = last_fix_.t_s;
  const double since = t - last_imu_.t_s;
  if (since < config_.imu_predict_after_s) return false;
  // A healthy IMU whose samples are only late (a loaded machine) keeps the
  // held command; a failing one (refused samples) or a silent one
  // (state_timeout_s) is flown on the prediction.
  if (!imu_failing_ && since < config_.state_timeout_s) return false;
  if (!predict(t, since)) return false;
  ++steps_without_imu_;
  return true;
}

// The outage is measured on mission time, the clock the samples are stamped
// with: on the vehicle the flight computer's own clock, against a simulator
// the simulator's, so a simulator that stalls (a loaded test machine) stalls
// the outage with it instead of making the vehicle fly open loop.
std::optional<Rotors> EstimateSource::watch(double now_s) {
  if (!have_imu_) return std::nullopt;
  const double since = now_s - last_imu_.t_s;
  if (since < config_.state_timeout_s && nav_.valid()) return std::nullopt;
  // Fixes still coming: flyOnNewFix() flies on the predicted attitude.
  if (predictor_.valid() && have_fix_ && now_s - last_fix_.t_s <= nav_.config().fix_deadline_s)
    return std::nullopt;
  return descent(since, true);
}

}  // namespace mcq::onboard
