#include "faults/fault_schedule.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mcq::sim {

const char* toString(FaultKind kind) {
  switch (kind) {
    case FaultKind::LidarDropout: return "lidar_dropout";
    case FaultKind::RotorDegradation: return "rotor_degradation";
    case FaultKind::BatteryCellLoss: return "battery_cell_loss";
    case FaultKind::StateDropout: return "state_dropout";
    case FaultKind::ImuFailure: return "imu_failure";
  }
  return "?";
}

std::string describe(const Fault& f) {
  char buf[160];
  switch (f.kind) {
    case FaultKind::LidarDropout:
      std::snprintf(buf, sizeof buf, "lidar_dropout from %.2f s", f.at_s);
      break;
    case FaultKind::StateDropout:
      std::snprintf(buf, sizeof buf, "state_dropout from %.2f s", f.at_s);
      break;
    case FaultKind::ImuFailure:
      std::snprintf(buf, sizeof buf, "imu_failure (NaN samples) from %.2f s", f.at_s);
      break;
    case FaultKind::RotorDegradation:
      std::snprintf(buf, sizeof buf, "rotor_degradation: rotor %d at %.0f %% of its commanded speed from %.2f s",
                    f.rotor, 100.0 * f.speed_factor, f.at_s);
      break;
    case FaultKind::BatteryCellLoss:
      std::snprintf(buf, sizeof buf, "battery_cell_loss: %.0f %% of the capacity lost at %.2f s",
                    100.0 * f.capacity_fraction, f.at_s);
      return buf;  // instantaneous and permanent
  }
  char span[64];
  if (std::isinf(f.duration_s)) std::snprintf(span, sizeof span, " to the end of the run");
  else std::snprintf(span, sizeof span, " for %.2f s", f.duration_s);
  return std::string(buf) + span;
}

FaultSchedule::FaultSchedule(std::vector<Fault> faults) : faults_(std::move(faults)) {
  for (const auto& f : faults_) {
    if (!std::isfinite(f.at_s) || f.at_s < 0.0) throw std::invalid_argument("fault start must be >= 0 s");
    if (!(f.duration_s > 0.0)) throw std::invalid_argument("fault duration must be > 0 s");
    if (f.kind == FaultKind::RotorDegradation) {
      if (f.rotor < 1 || f.rotor > 8) throw std::invalid_argument("rotor must be 1..8");
      if (!(f.speed_factor > 0.0 && f.speed_factor <= 1.0)) throw std::invalid_argument("speed_factor must be in (0, 1]");
    }
    if (f.kind == FaultKind::BatteryCellLoss &&
        !(f.capacity_fraction > 0.0 && f.capacity_fraction < 1.0))
      throw std::invalid_argument("capacity_fraction must be in (0, 1)");
  }
}

bool FaultSchedule::lidarDropped(double t) const {
  for (const auto& f : faults_)
    if (f.kind == FaultKind::LidarDropout && f.activeAt(t)) return true;
  return false;
}

bool FaultSchedule::stateDropped(double t) const {
  for (const auto& f : faults_)
    if (f.kind == FaultKind::StateDropout && f.activeAt(t)) return true;
  return false;
}

bool FaultSchedule::imuFailed(double t) const {
  for (const auto& f : faults_)
    if (f.kind == FaultKind::ImuFailure && f.activeAt(t)) return true;
  return false;
}

bool FaultSchedule::hasStateDropout() const {
  for (const auto& f : faults_)
    if (f.kind == FaultKind::StateDropout) return true;
  return false;
}

std::array<double, 8> FaultSchedule::rotorSpeedFactors(double t) const {
  std::array<double, 8> k;
  k.fill(1.0);
  for (const auto& f : faults_)
    if (f.kind == FaultKind::RotorDegradation && f.activeAt(t)) k[static_cast<std::size_t>(f.rotor - 1)] *= f.speed_factor;
  return k;
}

double FaultSchedule::capacityLostFraction(double t) const {
  // Each loss takes its fraction of what is left: two 50 % losses leave 25 %.
  double left = 1.0;
  for (const auto& f : faults_)
    if (f.kind == FaultKind::BatteryCellLoss && t >= f.at_s) left *= 1.0 - f.capacity_fraction;
  return 1.0 - left;
}

std::vector<const Fault*> FaultSchedule::startingIn(double t0, double t1) const {
  std::vector<const Fault*> out;
  for (const auto& f : faults_)
    if (f.at_s > t0 && f.at_s <= t1) out.push_back(&f);
  return out;
}

std::vector<const Fault*> FaultSchedule::endingIn(double t0, double t1) const {
  std::vector<const Fault*> out;
  for (const auto& f : faults_)
    if (f.kind != FaultKind::BatteryCellLoss && std::isfinite(f.end_s()) && f.end_s() > t0 && f.end_s() <= t1)
      out.push_back(&f);
  return out;
}

}  // namespace mcq::sim
