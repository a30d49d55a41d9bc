#pragma once
// The fault schedule file: a `faults:` list in any YAML file (a scenario file
// carries its own, so that one file describes a whole test case).
//
//   faults:
//     - {kind: lidar_dropout, at_s: 30, duration_s: 3}
//     - {kind: state_dropout, at_s: 20, duration_s: 1}   # VehicleState withheld, IMU kept
//     - {kind: imu_failure, at_s: 30, duration_s: 0.5}   # ImuSample carries NaN
//     - {kind: rotor_degradation, at_s: 20, rotor: 3, speed_factor: 0.9}   # duration_s optional
//     - {kind: battery_cell_loss, at_s: 60, capacity_fraction: 0.25}
//
// Every error names the file, the field and the line.

#include <stdexcept>
#include <string>

#include "faults/fault_schedule.hpp"

namespace mcq::sim {

class FaultError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// No `faults` key (or an empty list) gives an empty schedule. Other keys of
// the document are ignored (they belong to the scenario).
FaultSchedule parseFaultsYaml(const std::string& text, const std::string& source = "<text>");
FaultSchedule loadFaultsYaml(const std::string& path);

}  // namespace mcq::sim
