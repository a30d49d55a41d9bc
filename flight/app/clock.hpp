#pragma once
// The flight process's one source of time (no DDS here, so it can be tested
// alone). Libraries never read a clock: they take t as an argument, and the
// process layer gets every t it hands them from a Clock.
//
// Two kinds of time are kept apart on purpose:
//  - mission time: the clock the vehicle's data is stamped with (the
//    simulator's in simulation, the flight computer's on the vehicle). Every
//    decision, record, acknowledgement and event is stamped with it;
//  - wall time: the process's monotonic clock, used only where time runs by
//    itself ("paced"): watchdogs on lost data and the NMPC's compute cap. In
//    lockstep the simulation waits for us, so a wall-clock bound would only
//    make a run depend on the machine's load; there it is never used.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace mcq::flight {

// One sample of the simulator's clock topic (the fields that matter here).
struct SimTick {
  std::uint64_t step = 0;   // control step index
  long long t_ns = 0;       // simulated time of that step, ns
  bool lockstep = true;     // the simulator waits for our command every step
};

class Clock {
 public:
  virtual ~Clock() = default;
  // Mission time, s; empty until the clock is known (first simulator tick).
  virtual std::optional<double> now_s() const = 0;
  // True when time advances by itself (real time, hardware); false in lockstep.
  // Unknown until the clock is known: false.
  virtual bool paced() const = 0;
  // Whether the clock's mode is known yet (a simulation clock learns it from
  // its first tick; the system clock knows it at once).
  virtual bool known() const = 0;
  // Feeds a simulator tick. Returns an empty string when taken, otherwise
  // why it was refused (the caller counts and reports it).
  virtual std::string onSimTick(const SimTick& tick) = 0;
  // Monotonic process time, s: for watchdogs and compute caps when paced().
  static double wall_s();
  // Wall time for compute caps: wall_s() when paced, otherwise 0 (no cap can
  // fire in lockstep). Safe to call from any thread.
  double capClock_s() const { return paced() ? wall_s() : 0.0; }
};

// Mission time from the simulator's clock topic.
class SimulationClock final : public Clock {
 public:
  std::optional<double> now_s() const override;
  bool paced() const override { return known_.load() && !lockstep_.load(); }
  bool known() const override { return known_.load(); }
  // Refuses non-finite or negative stamps, steps or stamps going backwards, a
  // step that repeats with another stamp, and a switch between lockstep and
  // real time during a run.
  std::string onSimTick(const SimTick& tick) override;
  std::uint64_t step() const { return step_; }

 private:
  std::atomic<bool> known_{false};
  std::atomic<bool> lockstep_{true};
  std::uint64_t step_ = 0;
  long long t_ns_ = 0;
};

// Mission time from the flight computer's monotonic clock (CLOCK_MONOTONIC):
// on the vehicle the estimator stamps its states on the same clock. Paced,
// known at once; simulator ticks are refused (a simulator on the vehicle's
// domain is a configuration error, not a time source).
class SystemClock final : public Clock {
 public:
  std::optional<double> now_s() const override { return wall_s(); }
  bool paced() const override { return true; }
  bool known() const override { return true; }
  std::string onSimTick(const SimTick& tick) override;
};

enum class ClockSource { Simulation, System };
// "sim" / "system"; empty when the name is not one of them.
std::optional<ClockSource> clockSourceFromName(const std::string& name);
std::unique_ptr<Clock> makeClock(ClockSource source);

}  // namespace mcq::flight
