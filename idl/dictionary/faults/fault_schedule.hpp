#pragma once
// Faults the test bench injects into a simulated flight, the way a
// hardware-in-the-loop campaign pulls a connector or loads a motor: each one
// starts at a simulated time and lasts a while (or to the end of the run).
// The engine asks the schedule at every step; nothing here reads a clock, so a
// faulty run is as deterministic for a seed as a clean one.

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace mcq::sim {

enum class FaultKind {
  LidarDropout,      // no scan is taken or published (connector pulled)
  RotorDegradation,  // one motor reaches only speed_factor of its commanded speed
  BatteryCellLoss,   // capacity_fraction of the pack's capacity is lost at once
  StateDropout,      // no navigation estimate (VehicleState) is published; the IMU sample
                     // still is, and the clock says the state is missing (lockstep too)
  ImuFailure,        // the IMU's samples still come every step but carry no valid data
                     // (NaN attitude, rate and specific force): a failed sensor behind a
                     // live driver. The flight stack must reject them and stay safe.
};

struct Fault {
  FaultKind kind = FaultKind::LidarDropout;
  double at_s = 0.0;                                            // start, simulated s
  double duration_s = std::numeric_limits<double>::infinity();  // inf = to the end
  int rotor = 0;               // RotorDegradation: 1..8, allocation-matrix order (paper Eq. 1)
  double speed_factor = 1.0;   // RotorDegradation: (0, 1]
  double capacity_fraction = 0.0;  // BatteryCellLoss: (0, 1)
  bool activeAt(double t_s) const { return t_s >= at_s && t_s < at_s + duration_s; }
  double end_s() const { return at_s + duration_s; }
};

const char* toString(FaultKind kind);
// One line for events and logs, e.g. "lidar_dropout from 30 s for 3 s".
std::string describe(const Fault& fault);

class FaultSchedule {
 public:
  FaultSchedule() = default;
  explicit FaultSchedule(std::vector<Fault> faults);  // throws std::invalid_argument on bad values

  bool empty() const { return faults_.empty(); }
  const std::vector<Fault>& faults() const { return faults_; }

  bool lidarDropped(double t_s) const;
  bool stateDropped(double t_s) const;
  bool hasStateDropout() const;
  bool imuFailed(double t_s) const;
  // Per rotor, the fraction of the commanded speed it reaches at t (1 = healthy).
  std::array<double, 8> rotorSpeedFactors(double t_s) const;
  // Fraction of the battery capacity lost by t (battery cell losses add up, < 1).
  double capacityLostFraction(double t_s) const;

  // Faults that start or end in (t0, t1]: for the engine's events.
  std::vector<const Fault*> startingIn(double t0_s, double t1_s) const;
  std::vector<const Fault*> endingIn(double t0_s, double t1_s) const;

 private:
  std::vector<Fault> faults_;
};

}  // namespace mcq::sim
