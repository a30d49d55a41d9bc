#pragma once
// The onboard software as one object, without middleware and without a
// clock: samples and ground requests go in, rotor speeds, status and events
// come out, each call given the mission time it happens at. The flight
// process (flight/app) converts DDS samples into these calls and the outputs
// back into messages; unit tests call it directly with an inline job runner.
//
//   samples  onImu / onImuRefused / onFix / onScan / onBattery / rejectSample
//   ground   offerPlan / command / writeMap / report
//   steps    step (on the IMU sample just taken), stepWithoutImu,
//            stepOnNewFix, watch (paced, between samples)
//
// Inside: the EstimateSource (what a step flies on), the FlightStack
// (mission executive, reference, control), the ExplorationStage (the
// pipeline as a job on the runner, results at scan stamp + latency) and the
// FlightRecorder (mission log, map.bt, map snapshots).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "autonomy/exploration_pipeline.hpp"
#include "mission/command_gate.hpp"
#include "mission/ground_link.hpp"
#include "autonomy/flight_stack.hpp"
#include "onboard/checkpoint.hpp"
#include "onboard/estimate_source.hpp"
#include "onboard/exploration_stage.hpp"
#include "onboard/flight_recorder.hpp"
#include "onboard/job_runner.hpp"
#include "onboard/lidar_scan.hpp"

namespace mcq::onboard {

struct OnboardConfig {
  EstimateSourceConfig estimate;
  ExplorationStageConfig exploration;
  FlightRecorderConfig recorder;
  double status_period_s = 0.5;  // a status every this much simulated time (2 Hz)
  // Paced: a control step later than this after the previous one is
  // reported (event control_late, summary.txt): the machine did not keep up.
  double control_gap_report_s = 0.05;
  // The ground-link watch (tuning file, section ground_link; docs/ground-link.md).
  mission::GroundLinkConfig ground_link;
  // A copy of the exploration step for the live view (frontier sets, D*+
  // path, coarse map; OnboardOutputs::view) every this much simulated time;
  // 0: none. It changes nothing the flight computes.
  double view_period_s = 1.0;
};

struct OnboardEvent {
  double t_s = 0.0;  // the mission time it was reported at
  std::string code;
  std::string text;
  bool warning = false;
};

// Where the outputs go, in the order they are produced (the process
// publishes them; a test records them).
class OnboardOutputs {
 public:
  virtual ~OnboardOutputs() = default;
  // The rotor command answering `step` (0: not a simulator step), stamped t_s.
  virtual void rotors(std::uint64_t step, double t_s, const Rotors& omega_rad_s) = 0;
  virtual void status(const autonomy::FlightStatus& status) = 0;
  virtual void event(const OnboardEvent& event) = 0;
  // An exploration step's result carrying a view copy (step.view is set),
  // when it takes effect (docs/foxglove.md). By default dropped.
  virtual void view(const autonomy::ExplorationOutput& step) { (void)step; }
  // The newest status and event sequence numbers sent (0: none, or the
  // outputs do not number them), for the checkpoint.
  virtual std::uint32_t lastStatusSeq() const { return 0; }
  virtual std::uint32_t lastEventSeq() const { return 0; }
};

// How a step is asked for.
struct StepRequest {
  std::uint64_t step = 0;   // the simulator step answered (0: none)
  long long stamp_ns = 0;   // the answered sample's stamp (paced control-gap record)
  double now_s = 0.0;       // mission time (stamps the events)
  bool lockstep = true;     // results wait for their time (else taken when ready)
};

class Onboard {
 public:
  Onboard(const OnboardConfig& config, const autonomy::FlightStackConfig& stack,
          const autonomy::ExplorationPipelineConfig& pipeline, JobRunner& runner, OnboardOutputs& out);

  // ---- ground
  mission::PlanDecision offerPlan(const mission::MissionPlan& plan, double now_s);
  mission::CommandDecision command(mission::CommandKind kind, const std::string& issuer, double now_s);
  // A command as it came from the ground: the gate first (a replayed or
  // stale command, or a start that does not name the accepted plan, is
  // refused, counted and reported as command_refused), then the mission.
  mission::CommandDecision command(const mission::CommandEnvelope& c, double now_s);
  // Commands refused by the gate so far (MissionStatus.refused_commands).
  std::uint64_t refusedCommands() const { return gate_.refused(); }
  // The map now (after the job in flight), e.g. for the ground.
  bool writeMap(const std::string& path_bt) { return exploration_.writeMap(path_bt); }
  double mapResolution_m() const { return exploration_.resolution_m(); }
  // An event of the process layer, recorded and published like the others.
  void report(const std::string& code, const std::string& text, bool warning, double now_s);

  // ---- the ground link (mission/ground_link.hpp)
  // A ground heartbeat echoing the flight status stamped echo_t_s.
  void onGroundHeartbeat(double echo_t_s) { link_.onHeartbeat(echo_t_s); }
  // Whether the step at t_s would declare the link lost (lockstep: the
  // process waits, bounded, for a late heartbeat before it steps).
  bool groundLinkLossDue(double t_s) const { return link_.lossDue(t_s); }
  const mission::GroundLinkWatch& groundLink() const { return link_; }

  // ---- samples (finite and in time: the process layer checked them)
  void onImu(const control::ImuReading& imu, double now_s);
  void onImuRefused() { estimate_.onImuRefused(); }
  // False: refused (too old), counted and reported.
  bool onFix(const control::NavigationFix& fix, double now_s);
  void onScan(const LidarScanSample& scan);
  void onBattery(const autonomy::BatteryReading& battery) { stack_.onBattery(battery); }
  // A sample the process layer refused: counted, the first three of each
  // kind and every 100th reported.
  void rejectSample(const std::string& topic, const std::string& why, double now_s);

  // ---- steps
  // Something to fly on: a navigation fix has been had.
  bool ready() const { return estimate_.ready(); }
  // The step on the IMU sample just taken. Returns the rotor speeds sent.
  Rotors step(const StepRequest& request);
  // Lockstep hold before the start: the state is taken (and, with
  // `announce`, given to the supervisor and a status sent), nothing is flown.
  void holdStep(bool announce, double now_s);
  // A step at t_s whose IMU sample was refused: flown on the predicted
  // attitude, else the held command or the last-resort descent.
  Rotors stepWithoutImu(double t_s, const StepRequest& request);
  // Paced, without usable IMU samples: a new navigation fix drives a step on
  // the predicted attitude. Returns whether one was flown.
  bool stepOnNewFix(const StepRequest& request);
  // Paced, between samples: the last-resort descent when the IMU and the
  // fixes stopped.
  void watch(double now_s);

  // The end of the run: the job in flight is waited for, the summary
  // written (unless the mission's end wrote it) and a last status sent.
  void shutdown(double now_s);

  // ---- restarts (onboard/checkpoint.hpp, docs/restart.md)
  // A checkpoint to <log dir>/checkpoint now (the recorder writes them by
  // itself: at an accepted plan, at each phase change, every
  // checkpoint_every_s of a mission). False when the recorder is off or the
  // write failed (reported once per kind of failure, as checkpoint_failed).
  bool writeCheckpoint(double t_s, const std::string& reason);
  std::uint64_t checkpointsWritten() const { return checkpoints_written_; }
  // A restarted flight, before its first step: the stack, the counters, the
  // schedules and the map of the checkpoint. The phase goes on (an airborne
  // vehicle is never sent through a take-off again): it holds where the
  // first state finds it until the next exploration result plans from
  // there. At that first step the ground-link watch starts afresh and a
  // flight_recovered event says what was restored. Throws std::runtime_error
  // when the map cannot be restored.
  void restore(const LoadedCheckpoint& checkpoint);

  mission::Phase phase() const { return stack_.phase(); }
  // The supervisor has seen a state (commands are decided on it).
  bool stepped() const { return stepped_; }
  bool missionOver() const { return end_reported_; }
  double estimateTime_s() const { return estimate_.estimate().t_s; }
  autonomy::FlightStatus status() const { return stack_.status(); }
  const autonomy::FlightStack& stack() const { return stack_; }

 private:
  Rotors fly(const StepRequest& request);
  void applyResult(const autonomy::ExplorationOutput& out);
  void startExploration(const autonomy::VehicleEstimate& est);
  void post(const std::string& code, const std::string& text, bool warning);
  void saveMap();
  void finish();
  void finishRecovery(double t_s);
  void watchGroundLink(double t_s);

  OnboardConfig config_;
  OnboardOutputs& out_;
  autonomy::FlightStack stack_;
  EstimateSource estimate_;
  ExplorationStage exploration_;
  FlightRecorder recorder_;
  double goal_stall_s_;
  std::string last_exploration_error_;  // the last failed step's error (reported once)
  double now_s_ = 0.0;  // the mission time of the call in progress (stamps events)

  LidarScanSample scan_;  // the newest scan not yet started
  bool scan_pending_ = false;
  autonomy::ExplorationInput scan_in_;  // scratch
  std::uint64_t scans_not_mapped_ = 0;

  bool stepped_ = false;
  bool end_reported_ = false;
  double next_status_t_s_ = 0.0;
  double next_view_t_s_ = 0.0;
  bool have_answered_ = false;
  long long answered_ns_ = 0;
  double control_gap_max_s_ = 0.0;
  std::uint64_t control_gaps_ = 0;
  autonomy::PlannerCounters last_planner_;
  std::uint64_t stalled_goals_ = 0;
  std::map<std::string, std::uint64_t> rejected_by_kind_;
  mission::CommandGate gate_;
  mission::GroundLinkWatch link_;

  CheckpointStore checkpoints_;
  double next_checkpoint_t_s_ = 0.0;
  std::uint64_t checkpoints_written_ = 0;
  std::vector<double> checkpoint_ms_;  // wall time of each write (machine.txt)
  std::string last_checkpoint_error_;
  // Restored and not yet stepped: what the first step completes.
  bool recovering_ = false;
  Checkpoint recovered_;
  std::size_t recovered_cells_ = 0;
};

}  // namespace mcq::onboard
