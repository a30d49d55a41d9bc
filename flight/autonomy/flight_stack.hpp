#pragma once
// The onboard flight stack as one plain C++ object, wired from three parts:
//
//   MissionExecutive    phases, holds, landing, path, exploration results,
//                       the price of the way home (mission_executive.hpp)
//   ReferenceGenerator  the reference flown: as given, or around the scan's
//                       obstacles by the APF (reference_generator.hpp)
//   FlightRecord        hovering, acceleration and control-input extremes
//                       for the status and the log (flight_record.hpp)
//
// and the NMPC control chain (control::FlightController). The onboard layer
// (flight/onboard) feeds it samples and time, runs the ExplorationPipeline
// when it asks for it, and sends the rotor speeds step() returns. Nothing
// here reads a clock.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "autonomy/execution_gate.hpp"
#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/flight_record.hpp"
#include "autonomy/flight_types.hpp"
#include "autonomy/mission_executive.hpp"
#include "autonomy/reference_generator.hpp"
#include "control/flight_controller.hpp"

namespace mcq::autonomy {

// What a restarted flight needs of the stack to go on (onboard/checkpoint.hpp).
// The controller, the avoidance and the path start afresh.
struct FlightStackState {
  ExecutiveState executive;
  FlightRecordState record;
};

class FlightStack {
 public:
  explicit FlightStack(const FlightStackConfig& config = {});

  // From the ground.
  mission::PlanDecision offerPlan(const mission::MissionPlan& plan, double t_s);
  mission::CommandDecision command(mission::CommandKind kind, double t_s) { return executive_.command(kind, t_s); }

  // Sensor inputs (already validated by the process layer).
  void onBattery(const BatteryReading& battery) { executive_.onBattery(battery); }
  // A scan in the world frame; keeps the points near the sensor for the APF.
  void onScan(double t_s, const std::vector<Eigen::Vector3f>& points_W, const Eigen::Vector3d& origin_W);
  // The process layer counts samples it refused.
  void countRejectedSample() { record_.countRejectedSample(); }
  std::uint64_t rejectedSamples() const { return record_.rejectedSamples(); }
  // A valid scan arrived (for the scans-lost failsafe), whether or not it is mapped.
  void noteScan(double t_s) { executive_.noteScan(t_s); }

  // What the next exploration job should do (mode, home), and its result.
  void fillExplorationRequest(ExplorationInput& in) { executive_.fillExplorationRequest(in); }
  void applyExploration(const ExplorationOutput& out) { executive_.applyExploration(out); }

  // The 200 Hz step: rotor speeds for the vehicle state at est.t_s.
  std::array<double, 8> step(const VehicleEstimate& est);

  FlightStatus status() const;
  mission::Phase phase() const { return executive_.phase(); }
  const mission::MissionSupervisor& supervisor() const { return executive_.supervisor(); }
  std::vector<mission::Transition> takeTransitions() { return executive_.takeTransitions(); }
  const control::FlightController& controller() const { return controller_; }
  // How exploration results are flown (the plan's exploration.execution).
  const ExecutionGate& executionGate() const { return executive_.executionGate(); }
  // True once a mission has been flown and the vehicle is down again.
  bool missionEnded() const { return executive_.missionEnded(); }
  // Starts a new interval of the control extremes in status() (after a log row).
  void clearControlExtremes() { record_.clearControlExtremes(); }

  // For a checkpoint: the state, and a stack put back into one (the plan's
  // speed limit set again; the controller starts from the next state).
  FlightStackState state() const { return {executive_.state(), record_.state()}; }
  void restore(const FlightStackState& s);

 private:
  MissionExecutive executive_;
  ReferenceGenerator reference_;
  control::FlightController controller_;
  FlightRecord record_;
  double prev_step_t_s_ = -1.0;
  Eigen::Vector3d p_ref_W_ = Eigen::Vector3d::Zero();  // the last reference flown
};

}  // namespace mcq::autonomy
