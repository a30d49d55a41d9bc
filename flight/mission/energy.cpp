#include "mission/energy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcq::mission {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// First-order low-pass on irregular samples: weight 1 - exp(-dt / tau).
double lowPass(double prev, double x, double dt_s, double tau_s) {
  if (prev < 0.0) return x;
  const double a = tau_s > 0.0 ? 1.0 - std::exp(-std::max(0.0, dt_s) / tau_s) : 1.0;
  return prev + a * (x - prev);
}
}  // namespace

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

ReturnEnergyEstimator::ReturnEnergyEstimator(ReturnEnergyConfig config) : config_(config) {}

void ReturnEnergyEstimator::setPlanSpeed(double max_speed_m_s) {
  if (std::isfinite(max_speed_m_s) && max_speed_m_s > 0.0) plan_speed_m_s_ = max_speed_m_s;
}

void ReturnEnergyEstimator::reset() {
  power_W_ = speed_m_s_ = power_t_s_ = speed_t_s_ = -1.0;
}

void ReturnEnergyEstimator::update(double t_s, double power_W, double speed_m_s, bool following) {
  if (!std::isfinite(t_s)) return;
  if (std::isfinite(power_W) && power_W > 0.0) {
    power_W_ = lowPass(power_W_, power_W, power_t_s_ < 0.0 ? 0.0 : t_s - power_t_s_, config_.power_tau_s);
    power_t_s_ = t_s;
  }
  if (following && std::isfinite(speed_m_s) && speed_m_s >= 0.0) {
    speed_m_s_ = lowPass(speed_m_s_, speed_m_s, speed_t_s_ < 0.0 ? 0.0 : t_s - speed_t_s_, config_.speed_tau_s);
    speed_t_s_ = t_s;
  } else {
    speed_t_s_ = -1.0;  // a hold is not averaged in, nor bridged by the next dt
  }
}

double ReturnEnergyEstimator::returnSpeed_m_s() const {
  const double v = speed_m_s_ < 0.0 ? config_.initial_speed_frac * plan_speed_m_s_ : speed_m_s_;
  return std::clamp(v, config_.min_speed_frac * plan_speed_m_s_, plan_speed_m_s_);
}

EnergyModelConfig ReturnEnergyEstimator::model() const {
  EnergyModelConfig m = config_.model;
  m.return_speed_m_s = returnSpeed_m_s();
  return m;
}

double ReturnEnergyEstimator::energyToHome_J(double path_length_m) const {
  if (power_W_ <= 0.0) return kInf;
  return mission::energyToHome_J(path_length_m, power_W_, model());
}

}  // namespace mcq::mission
