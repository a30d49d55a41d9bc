#include "mission/energy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcq::mission {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void TimeAverage::add(double x, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !std::isfinite(x)) return;
  const double a = tau_s_ > 0.0 ? 1.0 - std::exp(-dt_s / tau_s_) : 1.0;
  sum_ += a * (x - sum_);
  weight_ += a * (1.0 - weight_);
}

double energyPerMetre_J_m(double power_W, const EnergyModelConfig& c) {
  if (!std::isfinite(power_W) || power_W < 0.0 || !(c.return_speed_m_s > 0.0) || !std::isfinite(c.return_speed_m_s))
    return kInf;
  return power_W / c.return_speed_m_s * (1.0 + c.margin_frac);
}

double energyToHome_J(double path_length_m, double power_W, const EnergyModelConfig& c) {
  if (!std::isfinite(path_length_m) || path_length_m < 0.0) return kInf;
  const double per_m = energyPerMetre_J_m(power_W, c);
  if (!std::isfinite(per_m)) return per_m;
  return per_m * path_length_m + power_W * (c.turn_time_s + c.landing_time_s);
}

ReturnEnergyEstimator::ReturnEnergyEstimator(ReturnEnergyConfig config)
    : config_(config), power_(config.power_tau_s), speed_(config.speed_tau_s) {}

void ReturnEnergyEstimator::setPlanSpeed(double max_speed_m_s) {
  if (std::isfinite(max_speed_m_s) && max_speed_m_s > 0.0) plan_speed_m_s_ = max_speed_m_s;
}

void ReturnEnergyEstimator::reset() {
  power_.reset();
  speed_.reset();
  has_power_t_ = has_speed_t_ = false;
}

void ReturnEnergyEstimator::update(double t_s, double power_W, double speed_m_s, bool following) {
  if (!std::isfinite(t_s)) return;
  // A sample stands for the time since the previous one (the first for none).
  if (std::isfinite(power_W) && power_W > 0.0) {
    if (has_power_t_) power_.add(power_W, t_s - power_t_s_);
    power_t_s_ = t_s;
    has_power_t_ = true;
  }
  if (following && std::isfinite(speed_m_s) && speed_m_s >= 0.0) {
    if (has_speed_t_) speed_.add(speed_m_s, t_s - speed_t_s_);
    speed_t_s_ = t_s;
    has_speed_t_ = true;
  } else {
    has_speed_t_ = false;  // a hold is not averaged in, nor bridged by the next sample
  }
}

ReturnEnergyState ReturnEnergyEstimator::state() const {
  ReturnEnergyState s;
  s.plan_speed_m_s = plan_speed_m_s_;
  s.power_sum = power_.sum();
  s.power_weight = power_.weight();
  s.speed_sum = speed_.sum();
  s.speed_weight = speed_.weight();
  s.power_t_s = power_t_s_;
  s.speed_t_s = speed_t_s_;
  s.has_power_t = has_power_t_;
  s.has_speed_t = has_speed_t_;
  return s;
}

void ReturnEnergyEstimator::restore(const ReturnEnergyState& s) {
  plan_speed_m_s_ = s.plan_speed_m_s;
  power_.restore(s.power_sum, s.power_weight);
  speed_.restore(s.speed_sum, s.speed_weight);
  power_t_s_ = s.power_t_s;
  speed_t_s_ = s.speed_t_s;
  has_power_t_ = s.has_power_t;
  has_speed_t_ = s.has_speed_t;
}

double ReturnEnergyEstimator::returnSpeed_m_s() const {
  const double v = speed_.valid() ? speed_.value() : config_.initial_speed_frac * plan_speed_m_s_;
  return std::clamp(v, config_.min_speed_frac * plan_speed_m_s_, plan_speed_m_s_);
}

EnergyModelConfig ReturnEnergyEstimator::model() const {
  EnergyModelConfig m = config_.model;
  m.return_speed_m_s = returnSpeed_m_s();
  return m;
}

double ReturnEnergyEstimator::energyToHome_J(double path_length_m) const {
  if (!power_.valid()) return kInf;
  return mission::energyToHome_J(path_length_m, power_.value(), model());
}

}  // namespace mcq::mission
