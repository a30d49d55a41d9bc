#include "app/clock.hpp"

#include <time.h>

namespace mcq::flight {

double Clock::wall_s() {
  // CLOCK_MONOTONIC: never steps with NTP or the operator's date command.
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::optional<double> SimulationClock::now_s() const {
  if (!known_.load()) return std::nullopt;
  return 1e-9 * static_cast<double>(t_ns_);
}

std::string SimulationClock::onSimTick(const SimTick& tick) {
  if (tick.t_ns < 0) return "negative simulated time " + std::to_string(tick.t_ns) + " ns";
  if (!known_.load()) {
    lockstep_.store(tick.lockstep);
    step_ = tick.step;
    t_ns_ = tick.t_ns;
    known_.store(true);
    return {};
  }
  if (tick.lockstep != lockstep_.load())
    return std::string("clock switches to ") + (tick.lockstep ? "lockstep" : "real time") +
           " during the run";
  if (tick.step < step_) return "step goes backwards (" + std::to_string(tick.step) + " after " +
                                std::to_string(step_) + ")";
  if (tick.t_ns < t_ns_) return "simulated time goes backwards";
  if (tick.step == step_ && tick.t_ns != t_ns_) return "step " + std::to_string(tick.step) + " repeats with another time";
  if (tick.step > step_ && tick.t_ns == t_ns_) return "time stands still across steps";
  step_ = tick.step;
  t_ns_ = tick.t_ns;
  return {};
}

std::string SystemClock::onSimTick(const SimTick&) {
  return "a simulator clock on the domain while flying on the system clock";
}

std::optional<ClockSource> clockSourceFromName(const std::string& name) {
  if (name == "sim") return ClockSource::Simulation;
  if (name == "system") return ClockSource::System;
  return std::nullopt;
}

std::unique_ptr<Clock> makeClock(ClockSource source) {
  if (source == ClockSource::System) return std::make_unique<SystemClock>();
  return std::make_unique<SimulationClock>();
}

}  // namespace mcq::flight
