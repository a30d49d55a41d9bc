#include "onboard/onboard.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace mcq::onboard {

using mission::Phase;

namespace {
std::string fmt2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}
std::string fmt3(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.1f, %.1f, %.1f", v.x(), v.y(), v.z());
  return buf;
}
}  // namespace

Onboard::Onboard(const OnboardConfig& config, const autonomy::FlightStackConfig& stack,
                 const autonomy::ExplorationPipelineConfig& pipeline, JobRunner& runner, OnboardOutputs& out)
    : config_(config),
      out_(out),
      stack_(stack),
      estimate_(config.estimate, stack.controller.vehicle,
                [this](const std::string& code, const std::string& text, bool warning) { post(code, text, warning); }),
      exploration_(pipeline, config.exploration, runner),
      recorder_(config.recorder),
      goal_stall_s_(pipeline.goal_progress.stall_s),
      link_(config.ground_link),
      checkpoints_(config.recorder.log_dir) {}

void Onboard::post(const std::string& code, const std::string& text, bool warning) {
  OnboardEvent e{now_s_, code, text, warning};
  out_.event(e);
  recorder_.event(now_s_, code, text);
}

void Onboard::report(const std::string& code, const std::string& text, bool warning, double now_s) {
  now_s_ = now_s;
  post(code, text, warning);
}

void Onboard::rejectSample(const std::string& topic, const std::string& why, double now_s) {
  now_s_ = now_s;
  stack_.countRejectedSample();
  const auto n = stack_.rejectedSamples();
  // The first three of each kind (topic and reason, numbers left out) and
  // then every 100th: each kind is named, a flood does not flood the log.
  std::string kind = topic + ":";
  for (char ch : why)
    if (!std::isdigit(static_cast<unsigned char>(ch))) kind += ch;
  const auto k = ++rejected_by_kind_[kind];
  if (k <= 3 || k % 100 == 0)
    post("sample_rejected", topic + ": " + why + " (" + std::to_string(k) + " of this kind, " + std::to_string(n) +
                                " rejected so far)",
         true);
}

mission::PlanDecision Onboard::offerPlan(const mission::MissionPlan& plan, double now_s) {
  now_s_ = now_s;
  const auto d = stack_.offerPlan(plan, now_s);
  post(d.accepted ? "plan_accepted" : "plan_rejected",
       "plan '" + plan.plan_id + "' v" + std::to_string(plan.version) + ": " + d.reason, !d.accepted);
  // A new plan is what a restart before the start needs.
  if (d.accepted && d.reason.find("already accepted") == std::string::npos) writeCheckpoint(now_s, "plan");
  return d;
}

mission::CommandDecision Onboard::command(mission::CommandKind kind, const std::string& issuer, double now_s) {
  now_s_ = now_s;
  const auto d = stack_.command(kind, now_s);
  if (d.accepted && kind == mission::CommandKind::Start) {
    recorder_.missionStarted(now_s);
    link_.missionStarted(now_s);
  }
  post(d.accepted ? "command_accepted" : "command_rejected",
       std::string(mission::toString(kind)) + " from " + issuer + ": " + d.reason, !d.accepted);
  return d;
}

mission::CommandDecision Onboard::command(const mission::CommandEnvelope& c, double now_s) {
  now_s_ = now_s;
  const autonomy::FlightStatus st = stack_.status();
  const auto now_ns = static_cast<std::int64_t>(std::llround(now_s * 1e9));
  if (auto why = gate_.admit(c, now_ns, {st.plan_id, st.plan_version})) {
    post("command_refused",
         std::string(mission::toString(c.kind)) + " from " + c.issuer + " refused: " + *why + " (" +
             std::to_string(gate_.refused()) + " refused so far)",
         true);
    return {false, "refused: " + *why};
  }
  return command(c.kind, c.issuer, now_s);
}

void Onboard::onImu(const control::ImuReading& imu, double now_s) {
  now_s_ = now_s;
  estimate_.onImu(imu);
}

bool Onboard::onFix(const control::NavigationFix& fix, double now_s) {
  if (estimate_.onFix(fix)) return true;
  rejectSample("vehicle state",
               "older than the " + std::to_string(config_.estimate.navigator.fix_deadline_s) + " s estimate deadline",
               now_s);
  return false;
}

void Onboard::onScan(const LidarScanSample& scan) {
  scan_.t_s = scan.t_s;
  scan_.points_L.assign(scan.points_L.begin(), scan.points_L.end());
  scan_.p_B_L = scan.p_B_L;
  scan_.max_range_m = scan.max_range_m;
  scan_pending_ = true;
  // A valid scan (the scans-lost failsafe), whether or not it is mapped.
  stack_.noteScan(scan.t_s);
}

void Onboard::holdStep(bool announce, double now_s) {
  now_s_ = now_s;
  const auto& est = estimate_.measured();
  if (!announce) return;
  stack_.step(est);  // Idle: the supervisor sees the state, the rotors stay off
  stepped_ = true;
  out_.status(stack_.status());
}

Rotors Onboard::step(const StepRequest& request) {
  now_s_ = request.now_s;
  estimate_.measured();
  return fly(request);
}

Rotors Onboard::stepWithoutImu(double t_s, const StepRequest& request) {
  now_s_ = request.now_s;
  if (auto omega = estimate_.withoutImu(t_s, mission::isAirborne(stack_.phase()))) {
    out_.rotors(request.step, t_s, *omega);
    estimate_.onCommand(t_s, *omega);
    return *omega;
  }
  return fly(request);
}

bool Onboard::stepOnNewFix(const StepRequest& request) {
  now_s_ = request.now_s;
  if (request.lockstep || !mission::isAirborne(stack_.phase())) return false;
  if (!estimate_.flyOnNewFix()) return false;
  fly(request);
  return true;
}

void Onboard::watch(double now_s) {
  now_s_ = now_s;
  if (!mission::isAirborne(stack_.phase())) return;
  if (auto omega = estimate_.watch(now_s)) {
    out_.rotors(0, estimate_.estimate().t_s, *omega);
    estimate_.onCommand(now_s, *omega);
  }
}

void Onboard::applyResult(const autonomy::ExplorationOutput& out) {
  if (!out.error.empty()) {
    // Reported each time it changes, not at every scan.
    if (out.error != last_exploration_error_)
      post("exploration_failed", "exploration step failed: " + out.error + " (no goal; homing)", true);
    last_exploration_error_ = out.error;
  } else {
    last_exploration_error_.clear();
  }
  last_planner_ = out.planner;
  stalled_goals_ = out.stalled_goals;
  const auto before = stack_.status();
  stack_.applyExploration(out);
  if (out.kind == autonomy::GoalKind::Reposition && out.new_goal)
    post("reposition", "global re-position to (" + fmt3(out.goal_W) + "): no directly accessible frontier", false);
  if (out.goal_stalled)
    post("goal_stalled", "goal (" + fmt3(out.stalled_goal_W) + ") set aside: no progress towards it for " +
                             fmt2(goal_stall_s_) + " s",
         false);
  if (!out.note.empty() && out.kind == autonomy::GoalKind::None && before.goal_valid) post("no_goal", out.note, false);
  if (out.view) out_.view(out);
}

void Onboard::startExploration(const autonomy::VehicleEstimate& est) {
  scan_in_.t_s = scan_.t_s;
  std::size_t dropped = 0;
  scanToWorld(scan_, est, scan_in_.points_W, scan_in_.origin_W, dropped);
  if (dropped > 0)
    rejectSample("lidar scan", std::to_string(dropped) + " non-finite or out-of-range points dropped", now_s_);
  stack_.onScan(scan_in_.t_s, scan_in_.points_W, scan_in_.origin_W);
  // On a dead-reckoned pose a scan still feeds the avoidance (its points are
  // placed consistently with the state flown) but is not mapped: the map is
  // built on navigation fixes only.
  if (est.dead_reckoned || est.attitude_predicted) {
    ++scans_not_mapped_;
    return;
  }
  stack_.fillExplorationRequest(scan_in_);
  if (config_.view_period_s > 0.0 && scan_in_.t_s >= next_view_t_s_) {
    scan_in_.view = true;
    next_view_t_s_ = scan_in_.t_s + config_.view_period_s;
  }
  auto snapshots = end_reported_ ? std::vector<std::string>{} : recorder_.snapshotsBefore(scan_in_.t_s);
  exploration_.submit(std::move(scan_in_), std::move(snapshots));
  scan_in_ = autonomy::ExplorationInput{};
}

// One control step on the estimate source's state.
Rotors Onboard::fly(const StepRequest& request) {
  const autonomy::VehicleEstimate& est = estimate_.estimate();
  const double t = est.t_s;
  if (recovering_) finishRecovery(t);
  if (auto result = exploration_.due(t, request.lockstep)) applyResult(*result);
  watchGroundLink(t);
  if (scan_pending_ && !exploration_.busy()) {
    startExploration(est);
    scan_pending_ = false;
  }

  const Rotors omega = stack_.step(est);
  stepped_ = true;
  out_.rotors(request.step, t, omega);
  estimate_.onCommand(t, omega);
  // Paced: how late the control loop ran. It answers the newest IMU sample,
  // so a flight process starved of CPU shows as a gap between answered
  // stamps, during which the simulator held the last rotor command, as ESCs
  // do: a real-time run is only as good as this.
  if (!request.lockstep && have_answered_) {
    const double gap_s = static_cast<double>(request.stamp_ns - answered_ns_) * 1e-9;
    control_gap_max_s_ = std::max(control_gap_max_s_, gap_s);
    if (gap_s > config_.control_gap_report_s) {
      ++control_gaps_;
      if (control_gaps_ <= 3 || control_gaps_ % 100 == 0)
        post("control_late", "no control step for " + fmt2(gap_s) + " s of mission time (" +
                                 std::to_string(control_gaps_) + " such gaps): the last rotor command was held",
             true);
    }
  }
  answered_ns_ = request.stamp_ns;
  have_answered_ = true;

  const auto transitions = stack_.takeTransitions();
  for (const auto& tr : transitions)
    post("phase", std::string(mission::toString(tr.from)) + " -> " + mission::toString(tr.to) + ": " + tr.reason,
         false);
  if (t >= next_status_t_s_) {
    out_.status(stack_.status());
    next_status_t_s_ = t + config_.status_period_s;
  }
  if (recorder_.rowDue(t, stack_.phase(), end_reported_)) {
    recorder_.row(stack_.status());
    stack_.clearControlExtremes();
  }
  if (recorder_.mapDue(t, stack_.phase())) saveMap();
  if (!end_reported_ && stack_.missionEnded()) {
    end_reported_ = true;
    link_.missionEnded();
    const auto s = stack_.status();
    post("mission_end", std::string("mission over: ") + mission::toString(s.phase) + ", explored " +
                            std::to_string(static_cast<int>(s.explored_volume_m3)) + " m^3, " +
                            std::to_string(s.repositions) + " re-positions",
         false);
    exploration_.writeSnapshots(recorder_.snapshotsAtEnd(t));
    finish();
    out_.status(stack_.status());
  }
  // Checkpoints: at each phase change (the end's included), and every
  // checkpoint_every_s while a mission is flown.
  if (!transitions.empty())
    writeCheckpoint(t, end_reported_ ? "end" : "phase");
  else if (!end_reported_ && stack_.phase() != Phase::Idle && t >= next_checkpoint_t_s_)
    writeCheckpoint(t, "period");
  return omega;
}

bool Onboard::writeCheckpoint(double t_s, const std::string& reason) {
  const double every = config_.recorder.checkpoint_every_s;
  if (!recorder_.on() || every <= 0.0) return false;
  next_checkpoint_t_s_ = t_s + every;
  Checkpoint cp;
  cp.t_s = t_s;
  cp.reason = reason;
  cp.stack = stack_.state();
  cp.gate = gate_.state();
  cp.onboard.control_gap_max_s = control_gap_max_s_;
  cp.onboard.control_gaps = control_gaps_;
  cp.onboard.scans_not_mapped = scans_not_mapped_;
  cp.onboard.stalled_goals = stalled_goals_;
  cp.onboard.rejected_by_kind = rejected_by_kind_;
  cp.onboard.end_reported = end_reported_;
  cp.recorder = recorder_.schedule();
  cp.last_status_seq = out_.lastStatusSeq();
  cp.last_event_seq = out_.lastEventSeq();
  const auto& wall = config_.exploration.wall_s;
  const double w0 = wall ? wall() : 0.0;
  try {
    // At a phase change the logs first: what the checkpoint says was sent
    // is on the disk (the periodic ones leave that to the kernel's flush).
    if (reason != "period") recorder_.sync();
    checkpoints_.write(cp, [this](const std::string& path) { return exploration_.writeMap(path); });
    if (wall) checkpoint_ms_.push_back(1e3 * (wall() - w0));
  } catch (const std::exception& e) {
    const std::string why = e.what();
    if (why != last_checkpoint_error_) post("checkpoint_failed", "checkpoint not written: " + why, true);
    last_checkpoint_error_ = why;
    return false;
  }
  last_checkpoint_error_.clear();
  ++checkpoints_written_;
  return true;
}

void Onboard::restore(const LoadedCheckpoint& loaded) {
  const Checkpoint& cp = loaded.checkpoint;
  stack_.restore(cp.stack);
  gate_.restore(cp.gate);
  control_gap_max_s_ = cp.onboard.control_gap_max_s;
  control_gaps_ = cp.onboard.control_gaps;
  scans_not_mapped_ = cp.onboard.scans_not_mapped;
  stalled_goals_ = cp.onboard.stalled_goals;
  rejected_by_kind_ = cp.onboard.rejected_by_kind;
  end_reported_ = cp.onboard.end_reported;
  recovered_cells_ = 0;
  if (!loaded.map_path.empty()) {
    std::optional<mission::ExplorationParams> params;
    if (stack_.supervisor().hasPlan()) params = stack_.supervisor().plan().exploration;
    recovered_cells_ = exploration_.restoreMap(loaded.map_path, params);
  }
  checkpoints_.continueAfter(cp.number);
  recovered_ = cp;
  recovering_ = true;
}

void Onboard::finishRecovery(double t_s) {
  recovering_ = false;
  const Checkpoint& cp = recovered_;
  recorder_.resume(cp.recorder, t_s);
  const Phase ph = stack_.phase();
  // The start came over the link: a mission in flight watches it again from
  // now, as after a start (a stale proof from the checkpoint would declare
  // the link lost at once).
  if (!end_reported_ && mission::isAirborne(ph)) link_.missionStarted(t_s);
  next_checkpoint_t_s_ = t_s + config_.recorder.checkpoint_every_s;
  next_status_t_s_ = t_s;
  post("flight_recovered",
       "restarted from checkpoint " + std::to_string(cp.number) + " of t = " + fmt2(cp.t_s) + " s (" +
           fmt2(t_s - cp.t_s) + " s before this step): phase " + mission::toString(ph) + ", mission time " +
           fmt2(ph == Phase::Idle ? 0.0 : t_s - cp.stack.executive.supervisor.mission_start_t_s) + " s, map of " +
           std::to_string(recovered_cells_) +
           " cells" + (mission::isAirborne(ph) ? "; holding here until the next plan from the current state" : ""),
       true);
}

// The ground link, judged on the step's mission time: loss and reconnection
// are events; with home_on_loss the vehicle is sent home home_after_s after
// the loss (the supervisor decides, as for the ground's home command).
void Onboard::watchGroundLink(double t_s) {
  const auto u = link_.update(t_s);
  const auto& c = link_.config();
  if (u.change == mission::GroundLinkWatch::Change::Lost)
    post("ground_link_lost",
         "no heartbeat from the ground for " + fmt2(u.silent_s) + " s of mission time (limit " + fmt2(c.lost_after_s) +
             " s; " + (c.home_on_loss ? "home in " + fmt2(c.home_after_s) + " s unless it returns" : "exploring on") +
             ")",
         true);
  else if (u.change == mission::GroundLinkWatch::Change::Restored)
    post("ground_link_restored",
         "heartbeat from the ground again, " + fmt2(t_s - link_.lostAt_s()) + " s after the loss", false);
  if (u.turn_home) {
    const auto d = stack_.command(mission::CommandKind::Home, t_s);
    post("ground_link_home",
         "ground link lost for " + fmt2(t_s - link_.lostAt_s()) + " s: home " +
             (d.accepted ? "commanded: " : "refused: ") + d.reason,
         !d.accepted);
  }
}

void Onboard::saveMap() {
  if (!recorder_.on()) return;
  const std::string path = recorder_.mapPath();
  const std::string tmp = path + ".tmp";
  // Write then rename: a reader never sees half a map.
  if (exploration_.writeMap(tmp)) std::filesystem::rename(tmp, path);
}

void Onboard::shutdown(double now_s) {
  now_s_ = now_s;
  exploration_.drain();
  if (!end_reported_) finish();
  out_.status(stack_.status());
}

void Onboard::finish() {
  if (!recorder_.on()) return;
  saveMap();
  recorder_.sync();
  std::ostringstream extra, machine;
  auto d = exploration_.wallMs();
  if (!d.empty()) {
    std::sort(d.begin(), d.end());
    extra << "exploration_steps: " << d.size() << "\n";
    machine << "exploration_step_ms_median: " << d[d.size() / 2] << "\n"
            << "exploration_step_ms_p95: " << d[d.size() * 95 / 100] << "\n"
            << "exploration_step_ms_max: " << d.back() << "\n";
    // Where the time went: the worker thread's CPU time of the step and of
    // each part (median, p95; the parts' medians need not add up to the step's).
    const auto stat = [&machine](const std::string& name, std::vector<double> v) {
      if (v.empty()) return;
      std::sort(v.begin(), v.end());
      machine << name << "_median: " << v[v.size() / 2] << "\n"
              << name << "_p95: " << v[v.size() * 95 / 100] << "\n";
    };
    stat("exploration_step_cpu_ms", exploration_.cpuMs());
    const auto& parts = exploration_.timings();
    const auto part = [&parts](double autonomy::StepTiming::*field) {
      std::vector<double> v;
      for (const auto& t : parts) v.push_back(t.*field);
      return v;
    };
    stat("exploration_map_cpu_ms", part(&autonomy::StepTiming::map_ms));
    stat("exploration_cost_layer_cpu_ms", part(&autonomy::StepTiming::cost_layer_ms));
    stat("exploration_frontiers_cpu_ms", part(&autonomy::StepTiming::frontiers_ms));
    stat("exploration_classify_cpu_ms", part(&autonomy::StepTiming::classify_ms));
    stat("exploration_home_plan_cpu_ms", part(&autonomy::StepTiming::home_ms));
    stat("exploration_goal_plan_cpu_ms", part(&autonomy::StepTiming::goal_ms));
  }
  extra << "exploration_execution: "
        << (stack_.executionGate().config().stop_and_plan ? "stop_and_plan" : "plan_while_flying") << "\n"
        << "exploration_results_deferred: " << stack_.executionGate().deferred() << "\n"
        << "late_exploration_results: " << exploration_.lateResults() << "\n"
        << "control_gap_max_s: " << control_gap_max_s_ << "\n"
        << "control_gaps_over_" << static_cast<int>(std::lround(config_.control_gap_report_s * 1000))
        << "ms: " << control_gaps_ << "\n"
        << "scans_not_mapped_dead_reckoning: " << scans_not_mapped_ << "\n"
        << "refused_commands: " << gate_.refused() << " (replayed " << gate_.replays() << ", stale " << gate_.stale()
        << ")\n"
        << "navigation_fixes_ignored: " << estimate_.ignoredFixes() << "\n"
        << "steps_answered_without_imu: " << estimate_.stepsWithoutImu() << "\n"
        << "steps_flown_on_predicted_attitude: " << estimate_.stepsPredicted() << "\n"
        << "nmpc_time_capped: " << stack_.controller().nmpcStatistics().time_capped << "\n"
        << "goals_set_aside_no_progress: " << stalled_goals_ << "\n"
        << "planner_goal_searches: " << last_planner_.goal_searches << "\n"
        << "planner_goal_repairs: " << last_planner_.goal_repairs << "\n"
        << "planner_home_searches: " << last_planner_.home_searches << "\n"
        << "planner_home_repairs: " << last_planner_.home_repairs << "\n"
        << "planner_work_bound_hits: " << last_planner_.cap_hits << " (goal " << last_planner_.goal_cap_hits
        << ")\n"
        << "planner_layer_mb_max: " << last_planner_.max_layer_bytes / 1e6 << "\n"
        << "planner_search_mb_max: " << last_planner_.max_search_bytes / 1e6 << "\n";
  if (!checkpoint_ms_.empty()) {
    auto c = checkpoint_ms_;
    std::sort(c.begin(), c.end());
    machine << "checkpoints_written: " << c.size() << "\n"
            << "checkpoint_write_ms_median: " << c[c.size() / 2] << "\n"
            << "checkpoint_write_ms_max: " << c.back() << "\n";
  }
  recorder_.summary(stack_.status(), extra.str());
  recorder_.machine(machine.str());
}

}  // namespace mcq::onboard
