#include "app/flight_node.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <spdlog/spdlog.h>

#include "app/convert.hpp"
#include "app/exploration_worker.hpp"
#include "autonomy/mission_log.hpp"
#include "dds/node.hpp"
#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mission/validate.hpp"

namespace mcq::flight {

namespace topics = dds::topics;
using mission::Phase;

struct FlightNode::Impl {
  FlightNodeConfig config;
  std::shared_ptr<Clock> clock;  // the one source of mission and wall time
  autonomy::FlightStack stack;
  autonomy::ExplorationPipeline pipeline;
  ExplorationWorker worker;
  dds::Node node;

  dds::Reader<msg::SimClock> clock_r;
  dds::Reader<msg::VehicleState> state_r;
  dds::Reader<msg::ImuSample> imu_r;
  std::optional<dds::Reader<msg::LidarScan>> scan_r;
  dds::Reader<msg::BatteryState> battery_r;
  dds::Reader<msg::MissionPlan> plan_r;
  dds::Reader<msg::MissionCommand> command_r;
  dds::Reader<msg::MapRequest> map_req_r;
  dds::Writer<msg::ActuatorCommand> actuators_w;
  dds::Writer<msg::MissionStatus> status_w;
  dds::Writer<msg::Event> event_w;
  dds::Writer<msg::PlanAck> plan_ack_w;
  dds::Writer<msg::CommandAck> command_ack_w;
  dds::Writer<msg::MapChunk> map_chunk_w;

  std::unique_ptr<autonomy::MissionLog> log;

  // Lockstep bookkeeping (the simulator's clock topic).
  bool have_tick = false;
  msg::SimClock tick;  // the newest accepted tick: step, announced scan and battery
  bool have_state = false;
  std::uint64_t state_step = 0;
  long long last_state_ns = std::numeric_limits<long long>::min();
  // IMU samples drive the control steps; the navigator turns them and the
  // navigation fixes into the state flown (dead reckoning between and
  // without fixes).
  control::InertialNavigator nav;
  bool have_imu = false;
  std::uint64_t imu_step = 0;
  long long last_imu_ns = std::numeric_limits<long long>::min();
  long long answered_ns = std::numeric_limits<long long>::min();
  bool imu_lost = false;
  // IMU loss: attitude and rate from the vehicle model, driven by the rotor
  // commands sent, corrected by the fixes' velocity (docs/control.md).
  control::AttitudePredictor predictor;
  control::ImuReading last_imu_reading;  // the newest accepted IMU sample
  control::NavigationFix last_fix;       // the newest accepted navigation fix
  bool have_fix = false;
  bool imu_failing = false;  // the newest IMU sample taken was rejected for its content
  std::uint64_t steps_predicted = 0;
  // Lockstep: the newest step whose IMU sample was rejected for its content
  // (a failed sensor behind a live driver). The simulator still waits for
  // that step's answer; answerWithoutImu() gives it.
  std::uint64_t failed_imu_step = 0;
  long long failed_imu_ns = std::numeric_limits<long long>::min();
  double dead_reckoning_since_t_s = 0.0;
  std::uint64_t scans_not_mapped = 0;
  autonomy::VehicleEstimate est;
  std::uint32_t last_scan_seq = 0;
  long long last_battery_ns = -1;
  msg::LidarScan scan_msg;
  bool scan_pending = false;
  bool sim_stopped = false;

  double next_status_t = 0.0, next_log_t = 0.0, next_map_t = 0.0;
  std::uint32_t status_seq = 0, event_seq = 0;
  std::uint64_t late_results = 0;
  double control_gap_max_s = 0.0;  // paced: longest mission time between control steps
  std::uint64_t control_gaps = 0;  // paced: gaps above config.control_gap_report_s
  autonomy::PlannerCounters last_planner;  // D*+ work and memory (pipeline counters)
  std::uint64_t stalled_goals = 0;          // goals given up for no progress (pipeline)
  double goal_stall_s = 0.0;                // the pipeline's stall time, for the event text
  bool end_reported = false;
  bool stack_stepped = false;
  bool estimate_lost = false;   // flying on dead reckoning (no fresh navigation fix)
  std::uint64_t held_step = std::numeric_limits<std::uint64_t>::max();
  double last_held_status_wall_s = 0.0;

  // Scratch samples.
  msg::SimClock clock_in;
  msg::VehicleState state_in;
  msg::ImuSample imu_in;
  msg::BatteryState battery_in;
  msg::MissionPlan plan_in;
  msg::MissionCommand command_in;
  msg::MapRequest map_req_in;
  msg::ActuatorCommand command_out;
  msg::MissionStatus status_out;

  Impl(const FlightNodeConfig& c, std::shared_ptr<Clock> clk, const autonomy::FlightStackConfig& sc,
       const autonomy::ExplorationPipelineConfig& pc)
      : config(c),
        clock(std::move(clk)),
        stack(sc),
        pipeline(timed(pc)),
        worker(pipeline),
        node("mcq_flight", c.domain_id),
        clock_r(node.reader(topics::kClock)),
        state_r(node.reader(topics::kVehicleState)),
        imu_r(node.reader(topics::kImu)),
        battery_r(node.reader(topics::kBattery)),
        plan_r(node.reader(topics::kPlan)),
        command_r(node.reader(topics::kCommand)),
        map_req_r(node.reader(topics::kMapRequest)),
        actuators_w(node.writer(topics::kActuators)),
        status_w(node.writer(topics::kStatus)),
        event_w(node.writer(topics::kFlightEvent)),
        plan_ack_w(node.writer(topics::kPlanAck)),
        command_ack_w(node.writer(topics::kCommandAck)),
        map_chunk_w(node.writer(topics::kMapChunk)),
        nav(navigatorConfig(c, sc)),
        predictor(predictorConfig(c, sc)) {
    goal_stall_s = pc.goal_progress.stall_s;
    if (!config.log_dir.empty()) log = std::make_unique<autonomy::MissionLog>(config.log_dir);
    if (clock->known()) makeScanReader();
  }

  static control::InertialNavigatorConfig navigatorConfig(const FlightNodeConfig& c,
                                                           const autonomy::FlightStackConfig& sc) {
    control::InertialNavigatorConfig n = c.navigator;
    n.gravity_m_s2 = sc.controller.vehicle.gravity_m_s2;
    return n;
  }

  static control::AttitudePredictorConfig predictorConfig(const FlightNodeConfig& c,
                                                          const autonomy::FlightStackConfig& sc) {
    control::AttitudePredictorConfig p = c.predictor;
    p.vehicle = sc.controller.vehicle;
    return p;
  }

  // Mission time. Before the clock is known (nothing heard yet) events and
  // acknowledgements carry the last estimate's stamp (0 before any).
  double now_s() const { return clock->now_s().value_or(est.t_s); }
  bool lockstep() const { return !clock->paced(); }

  // Scans are reliable in lockstep (the clock announces them and we wait for
  // them), best effort when paced; the reader follows the clock's mode.
  void makeScanReader() {
    scan_r.emplace(node.reader(lockstep() ? topics::kLidarLockstep : topics::kLidar));
    spdlog::info("time: {}", lockstep() ? "simulator, lockstep" : "paced (real time)");
  }

  void event(const std::string& code, const std::string& text, bool error = false) {
    msg::Event m;
    m.stamp(stampOf(now_s()));
    m.seq(++event_seq);
    m.source("flight");
    m.severity(error ? msg::SEVERITY_WARNING : msg::SEVERITY_INFO);
    m.code(code);
    m.text(text);
    event_w.write(m);
    if (log) log->event(now_s(), code, text);
    if (error) spdlog::warn("{}: {}", code, text);
    else spdlog::info("{}: {}", code, text);
  }

  void rejectSample(const std::string& topic, const std::string& why) {
    stack.countRejectedSample();
    const auto n = stack.rejectedSamples();
    // Report the first three of each kind (topic and reason, numbers left
    // out) and then every 100th: each kind is named, a flood does not flood the log.
    std::string kind = topic + ":";
    for (char ch : why)
      if (!std::isdigit(static_cast<unsigned char>(ch))) kind += ch;
    const auto k = ++rejected_by_kind[kind];
    if (k <= 3 || k % 100 == 0)
      event("sample_rejected", topic + ": " + why + " (" + std::to_string(k) + " of this kind, " +
                                   std::to_string(n) + " rejected so far)", true);
  }
  std::map<std::string, std::uint64_t> rejected_by_kind;

  // ---- ground side ---------------------------------------------------------
  void handleGround() {
    while (plan_r.take(plan_in)) {
      const auto plan = toPlan(plan_in);
      const auto d = stack.offerPlan(plan, now_s());
      msg::PlanAck ack;
      ack.stamp(stampOf(now_s()));
      ack.plan_id(plan_in.plan_id());
      ack.version(plan_in.version());
      ack.accepted(d.accepted);
      ack.reason(d.reason);
      plan_ack_w.write(ack);
      event(d.accepted ? "plan_accepted" : "plan_rejected",
            "plan '" + plan.plan_id + "' v" + std::to_string(plan.version) + ": " + ack.reason(), !d.accepted);
    }
    // Commands wait for the first control step: they are decided on the
    // vehicle's state (a start before it would be refused for no reason the
    // operator can act on); the ground's timeout still bounds the wait.
    while (stack_stepped && command_r.take(command_in)) {
      msg::CommandAck ack;
      ack.stamp(stampOf(now_s()));
      ack.command_id(command_in.command_id());
      ack.issuer(command_in.issuer());
      ack.kind(command_in.kind());
      const auto kind = toCommand(command_in.kind());
      if (!kind) {
        ack.accepted(false);
        ack.reason("unknown command kind " + std::to_string(static_cast<int>(command_in.kind())));
      } else {
        const auto d = stack.command(*kind, now_s());
        ack.accepted(d.accepted);
        ack.reason(d.reason);
        event(d.accepted ? "command_accepted" : "command_rejected",
              std::string(mission::toString(*kind)) + " from " + command_in.issuer() + ": " + d.reason, !d.accepted);
      }
      command_ack_w.write(ack);
    }
    while (map_req_r.take(map_req_in)) serveMap(map_req_in);
  }

  void serveMap(const msg::MapRequest& req) {
    const std::string tmp = std::filesystem::temp_directory_path() /
                            ("mcq_map_" + std::to_string(::getpid()) + ".bt");
    const bool ok = worker.withIdlePipeline([&](const autonomy::ExplorationPipeline& p) { return p.writeMap(tmp); });
    std::vector<unsigned char> bytes;
    if (ok) {
      std::ifstream in(tmp, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::filesystem::remove(tmp);
    constexpr std::size_t kChunk = 256 * 1024;
    const auto count = static_cast<std::uint32_t>(std::max<std::size_t>(1, (bytes.size() + kChunk - 1) / kChunk));
    for (std::uint32_t i = 0; i < count; ++i) {
      msg::MapChunk c;
      c.request_id(req.request_id());
      c.issuer(req.issuer());
      c.index(i);
      c.count(ok ? count : 0);  // count 0: the map could not be written
      c.resolution_m(pipeline.mapper().config().resolution_m);
      const std::size_t b = i * kChunk, e = std::min(bytes.size(), b + kChunk);
      c.data().assign(bytes.begin() + static_cast<long>(b), bytes.begin() + static_cast<long>(e));
      map_chunk_w.write(c);
    }
    event("map_sent", std::to_string(bytes.size()) + " bytes to " + req.issuer(), !ok);
  }

  // ---- vehicle side --------------------------------------------------------
  void takeVehicleSamples() {
    while (battery_r.take(battery_in)) {
      autonomy::BatteryReading b;
      if (auto why = toBattery(battery_in, b)) rejectSample("battery", *why);
      else stack.onBattery(b);
      last_battery_ns = std::max<long long>(last_battery_ns, battery_in.stamp().t_ns());
    }
    while (clock_r.take(clock_in)) {
      if (auto why = tickProblem(clock_in)) {
        rejectSample("simulator clock", *why);
        continue;
      }
      SimTick t;
      t.step = clock_in.step();
      t.t_ns = clock_in.stamp().t_ns();
      t.lockstep = clock_in.lockstep();
      if (auto why = clock->onSimTick(t); !why.empty()) {
        rejectSample("simulator clock", why);
        continue;
      }
      if (!scan_r) makeScanReader();
      tick = clock_in;
      have_tick = true;
      last_tick_wall_s = Clock::wall_s();
      if (!tick.running()) sim_stopped = true;
    }
    // Content first (a bad sample is named for what is wrong with it), then
    // its place in time: never fly on a sample older than the last one taken.
    while (state_r.take(state_in)) {
      autonomy::VehicleEstimate e;
      if (auto why = toEstimate(state_in, e)) {
        rejectSample("vehicle state", *why);
        continue;
      }
      if (state_in.stamp().t_ns() == last_state_ns) continue;  // a repeat of the same step
      if (state_in.stamp().t_ns() < last_state_ns) {
        rejectSample("vehicle state", "stamp goes backwards");
        continue;
      }
      if (auto why = stepTimeProblem(state_in.step(), state_in.stamp().t_ns())) {
        rejectSample("vehicle state", *why);
        continue;
      }
      last_state_ns = state_in.stamp().t_ns();
      // Never fly on old data: a fix older than the deadline at the IMU's
      // time is refused (the navigator keeps dead reckoning).
      if (!nav.onFix({e.t_s, e.p_W, e.v_W})) {
        rejectSample("vehicle state", "older than the " + std::to_string(nav.config().fix_deadline_s) +
                                          " s estimate deadline");
        continue;
      }
      state_step = state_in.step();
      have_state = true;
      last_fix = {e.t_s, e.p_W, e.v_W};
      have_fix = true;
    }
    while (imu_r.take(imu_in)) {
      control::ImuReading r;
      if (auto why = toImu(imu_in, r)) {
        rejectSample("imu", *why);
        imu_failing = true;
        // Its step and stamp still say a step happened (when they are sound).
        const long long t_ns = imu_in.stamp().t_ns();
        if (lockstep() && have_tick && t_ns > last_imu_ns && t_ns > failed_imu_ns &&
            !stepTimeProblem(imu_in.step(), t_ns)) {
          failed_imu_step = imu_in.step();
          failed_imu_ns = t_ns;
        }
        continue;
      }
      if (imu_in.stamp().t_ns() == last_imu_ns) continue;  // a repeat of the same step
      if (imu_in.stamp().t_ns() < last_imu_ns) {
        rejectSample("imu", "stamp goes backwards");
        continue;
      }
      if (auto why = stepTimeProblem(imu_in.step(), imu_in.stamp().t_ns())) {
        rejectSample("imu", *why);
        continue;
      }
      const double prev_imu_t_s = static_cast<double>(last_imu_ns) * 1e-9;
      last_imu_ns = imu_in.stamp().t_ns();
      imu_step = imu_in.step();
      have_imu = true;
      nav.onImu(r);
      last_imu_reading = r;
      imu_failing = false;
      if (imu_lost) {
        imu_lost = false;
        event("imu_restored", "IMU samples back after " + fmt2(r.t_s - prev_imu_t_s) +
                                  " s: attitude and rate measured again");
      }
    }
    if (scan_r) {
      while (scan_r->take(state_scan_scratch)) {
        if (auto why = checkScan(state_scan_scratch)) {
          rejectSample("lidar scan", *why);
          continue;
        }
        if (auto why = scanTimeProblem(state_scan_scratch)) {
          rejectSample("lidar scan", *why);
          continue;
        }
        if (state_scan_scratch.seq() == last_scan_seq) continue;  // a repeat
        if (state_scan_scratch.seq() < last_scan_seq) {
          rejectSample("lidar scan", "sequence number goes backwards");
          continue;
        }
        if (auto why = scanSeqProblem(state_scan_scratch)) {
          rejectSample("lidar scan", *why);
          continue;
        }
        last_scan_seq = state_scan_scratch.seq();
        std::swap(scan_msg, state_scan_scratch);
        scan_pending = true;
        stack.noteScan(toSeconds(scan_msg.stamp()));
      }
    }
  }
  msg::LidarScan state_scan_scratch;
  double last_tick_wall_s = 0.0;

  // What the Clock does not check (it has no step length): a tick must be
  // self-consistent (stamp = step x dt, dt in (0, 1] s), keep its step
  // length, and not jump ahead. In lockstep the simulator advances one step
  // per answered command, so a tick more than a step ahead is not ours
  // (following it would stall the run); paced, it may run ahead of a busy
  // flight loop, by at most 5 s plus 10x the wall time since the last tick.
  std::optional<std::string> tickProblem(const msg::SimClock& c) const {
    if (auto why = checkClock(c)) return why;
    if (!have_tick) return std::nullopt;
    if (c.dt_ns() != tick.dt_ns()) return std::string("step length changed mid-run");
    if (c.step() < tick.step() || c.lockstep() != tick.lockstep()) return std::nullopt;  // the Clock names these
    const double ahead_s = static_cast<double>(c.stamp().t_ns() - tick.stamp().t_ns()) * 1e-9;
    const double allowed_s = lockstep() ? static_cast<double>(tick.dt_ns()) * 1.5e-9
                                        : 5.0 + 10.0 * (Clock::wall_s() - last_tick_wall_s);
    if (ahead_s > allowed_s) return "step jumps " + std::to_string(ahead_s) + " s ahead of the clock";
    return std::nullopt;
  }

  // Future state or IMU stamps: in lockstep the stamp is the step's time and
  // at most two steps ahead of the clock; paced, at most 1 s.
  std::optional<std::string> stepTimeProblem(unsigned long long step, long long t) const {
    if (!have_tick) return std::nullopt;
    if (lockstep() && static_cast<long long>(step) * tick.dt_ns() != t)
      return std::string("stamp does not match its step");
    const long long tol = lockstep() ? 2 * tick.dt_ns() : 1000000000LL;
    if (t > tick.stamp().t_ns() + tol)
      return "stamp " + std::to_string(static_cast<double>(t - tick.stamp().t_ns()) * 1e-9) +
             " s ahead of the simulator clock";
    return std::nullopt;
  }

  // A scan must be fresh (never map or avoid on one older than 1 s) and not
  // from the future; its sequence number at most the next the clock announces.
  std::optional<std::string> scanTimeProblem(const msg::LidarScan& m) const {
    if (!have_tick) return std::nullopt;
    const double age_s = static_cast<double>(tick.stamp().t_ns() - m.stamp().t_ns()) * 1e-9;
    if (age_s > 1.0) return "stale: " + std::to_string(age_s) + " s older than the simulator clock";
    if (age_s < -0.5) return "stamp " + std::to_string(-age_s) + " s ahead of the simulator clock";
    return std::nullopt;
  }
  std::optional<std::string> scanSeqProblem(const msg::LidarScan& m) const {
    if (!have_tick) return std::nullopt;
    const std::uint32_t lead = lockstep() ? 1 : 2;
    if (m.seq() > tick.scan_seq() + lead)
      return "sequence number " + std::to_string(m.seq()) + " ahead of the clock's " + std::to_string(tick.scan_seq());
    return std::nullopt;
  }

  // A step is answered on a new IMU sample, once a navigation fix has ever
  // been had (nothing to dead-reckon from before).
  bool readyToAnswer() const {
    if (!have_imu || last_imu_ns <= answered_ns || !nav.valid()) return false;
    if (!lockstep()) return true;
    // Lockstep: everything the simulator published for this step must be in
    // (the IMU sample, the state if the clock says one was published, the
    // announced scan and battery sample), or a run would depend on which
    // topic's sample happened to arrive first.
    const bool state_there = !tick.state_published() || (have_state && state_step == imu_step);
    return have_tick && tick.step() == imu_step && state_there && last_scan_seq >= tick.scan_seq() &&
           last_battery_ns >= tick.battery_t_ns();
  }

  // Lockstep: this step's IMU sample came but was rejected, and everything
  // else the simulator published for the step is in (as readyToAnswer).
  bool imuFailedStepDue() const {
    if (!lockstep() || !have_tick || failed_imu_ns <= answered_ns || failed_imu_ns <= last_imu_ns) return false;
    if (tick.step() != failed_imu_step) return false;
    if (config.hold_until_start && stack.phase() == Phase::Idle) return false;  // the start is waited for
    const bool state_there = !tick.state_published() || (have_state && state_step == failed_imu_step);
    return state_there && last_scan_seq >= tick.scan_seq() && last_battery_ns >= tick.battery_t_ns();
  }

  // A step without a usable IMU sample cannot run the control loop, not even
  // the attitude loop. It is answered the way the simulator's zero-order hold
  // answers it in real time: the last command stays, and once no good IMU
  // sample has come for state_timeout_s (simulated), the last-resort
  // open-loop descent of watchEstimate(). So a lockstep run neither stalls on
  // a failed IMU nor flies differently from a real-time one.
  void answerWithoutImu() {
    const double t = static_cast<double>(failed_imu_ns) * 1e-9;
    const double since = have_imu ? t - static_cast<double>(last_imu_ns) * 1e-9 : t;
    ++steps_without_imu;
    if (flyOnPredictedAttitude(t, since)) {
      flyStep(failed_imu_step, failed_imu_ns);
      return;
    }
    if (since >= config.state_timeout_s || !nav.valid()) setLastResortDescent(since, mission::isAirborne(stack.phase()));
    command_out.step(failed_imu_step);
    command_out.stamp(stampOf(t));
    actuators_w.write(command_out);
    predictor.onCommand(t, toArray(command_out));
    answered_ns = failed_imu_ns;
  }
  std::uint64_t steps_without_imu = 0;

  static std::array<double, 8> toArray(const msg::ActuatorCommand& c) {
    std::array<double, 8> a{};
    for (std::size_t i = 0; i < 8; ++i) a[i] = c.omega_rad_s()[i];
    return a;
  }

  // A step at t without a usable IMU sample: when there is something to
  // predict from (an IMU sample and commands since) and a fresh navigation
  // fix, the state flown is the fix's position and velocity with the
  // predicted attitude and rate, flagged attitude_predicted (the supervisor's
  // failsafe: hold, then land in place). Returns false when it cannot.
  bool flyOnPredictedAttitude(double t, double since_imu_s) {
    if (!predictor.valid() || !have_fix || !have_imu) return false;
    const double fix_age = t - last_fix.t_s;
    if (fix_age < -1e-9 || fix_age > nav.config().fix_deadline_s) return false;
    predictor.onFix(last_fix);
    const control::AttitudePrediction pr = predictor.predict(t);
    est.t_s = t;
    est.p_W = last_fix.p_W;
    est.v_W = last_fix.v_W;
    est.q_WB = pr.q_WB;
    est.w_B = pr.w_B;
    est.dead_reckoned = false;
    est.attitude_predicted = true;
    if (since_imu_s >= config.state_timeout_s && !imu_lost) {
      imu_lost = true;
      event("imu_lost", "no usable IMU sample for " + fmt2(since_imu_s) +
                            " s: flying on the attitude predicted from the vehicle model and the rotor commands, "
                            "tilt corrected by the navigation fixes' velocity",
            true);
    }
    ++steps_predicted;
    return true;
  }

  // The last resort without an IMU (or without a state to dead-reckon from):
  // the imu_lost event once, and all rotors a little below hover in
  // command_out (off when not airborne). The caller stamps and writes it.
  void setLastResortDescent(double since_s, bool airborne) {
    if (!imu_lost) {
      imu_lost = true;
      event("imu_lost", "no usable IMU sample for " + fmt2(since_s) +
                            " s (or no state to dead-reckon from): open-loop descent, the last resort", true);
    }
    const auto& v = stack.controller().config().vehicle;
    const double hover = std::sqrt(v.mass_kg * v.gravity_m_s2 / (8.0 * v.thrust_coeff_N_s2));
    for (int i = 0; i < 8; ++i) command_out.omega_rad_s()[i] = airborne ? config.failsafe_descent_frac * hover : 0.0;
  }

  // The state flown this step, and the estimate_lost / estimate_restored
  // events when dead reckoning starts and ends.
  void updateEstimate() {
    const control::NavigationState n = nav.state();
    est.t_s = n.t_s;
    est.p_W = n.p_W;
    est.v_W = n.v_W;
    est.q_WB = n.q_WB;
    est.w_B = n.w_B;
    est.dead_reckoned = n.dead_reckoned;
    est.attitude_predicted = false;
    if (n.dead_reckoned && !estimate_lost) {
      estimate_lost = true;
      dead_reckoning_since_t_s = n.t_s - n.fix_age_s;
      event("estimate_lost", "no navigation fix for " + fmt2(n.fix_age_s) +
                                 " s: attitude on the IMU, position and velocity by dead reckoning", true);
    } else if (!n.dead_reckoned && estimate_lost) {
      estimate_lost = false;
      const Eigen::Vector3d c = nav.lastCorrection_W();
      event("estimate_restored", "navigation fix back after " + fmt2(n.t_s - dead_reckoning_since_t_s) +
                                     " s: dead-reckoning error " + fmt2(c.norm()) + " m (" + fmt2(c.x()) + ", " + fmt2(c.y()) +
                                     ", " + fmt2(c.z()) + ") faded out over " + fmt2(nav.config().blend_time_s) + " s");
    }
  }
  static std::string fmt2(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
  }

  // The pipeline times its parts with the worker thread's CPU clock (record
  // only): on a loaded machine wall time mostly measures waiting for a core.
  static autonomy::ExplorationPipelineConfig timed(autonomy::ExplorationPipelineConfig pc) {
    pc.stopwatch_s = [] { return ExplorationWorker::threadCpu_s(); };
    return pc;
  }

  void applyResult(const autonomy::ExplorationOutput& out) {
    last_planner = out.planner;
    stalled_goals = out.stalled_goals;
    const auto before = stack.status();
    stack.applyExploration(out);
    if (out.kind == autonomy::GoalKind::Reposition && out.new_goal)
      event("reposition", "global re-position to (" + fmt3(out.goal_W) + "): no directly accessible frontier");
    if (out.goal_stalled)
      event("goal_stalled", "goal (" + fmt3(out.stalled_goal_W) + ") set aside: no progress towards it for " +
                                fmt2(goal_stall_s) + " s");
    if (!out.note.empty() && out.kind == autonomy::GoalKind::None && before.goal_valid)
      event("no_goal", out.note);
  }

  static std::string fmt3(const Eigen::Vector3d& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.1f, %.1f, %.1f", v.x(), v.y(), v.z());
    return buf;
  }

  // Returns false when the step is held (not answered yet).
  bool controlStep() {
    // The stack runs on the IMU sample's stamp (the time its data describes);
    // in lockstep that is the clock's time exactly (readyToAnswer), paced it
    // is the newest sample, and staleness is watched on the clock.
    updateEstimate();
    // The predictor follows the measured attitude while there is one. A fix
    // newer than the sample (paced) waits: taken now it would look like a
    // prediction to correct.
    predictor.onImu(last_imu_reading);
    if (have_fix && last_fix.t_s <= last_imu_reading.t_s) predictor.onFix(last_fix);
    return flyStep(imu_step, last_imu_ns);
  }

  // One control step on `est`, answering step `step` stamped `stamp_ns`.
  bool flyStep(std::uint64_t step, long long stamp_ns) {
    const double t = est.t_s;
    // Lockstep: the simulation waits at its first step until the mission is
    // started, so every run starts its mission at the same simulated instant
    // and a seed gives the same run, whenever the operator's commands arrive.
    if (lockstep() && config.hold_until_start && stack.phase() == Phase::Idle) {
      // The held step is re-announced twice a (wall) second so the ground
      // sees a live vehicle while the simulation waits.
      const double now = Clock::wall_s();
      if (held_step != step || now - last_held_status_wall_s > 0.5) {
        stack.step(est);  // Idle: the supervisor sees the state, the rotors stay off
        stack_stepped = true;
        held_step = step;
        last_held_status_wall_s = now;
        fillStatus(stack.status(), ++status_seq, status_out);
        status_w.write(status_out);
      }
      return false;
    }
    // Exploration results take effect at scan stamp + latency (simulated time).
    if (worker.busy()) {
      if (lockstep()) {
        if (t + 1e-9 >= worker.jobStamp() + config.exploration_latency_s)
          if (auto out = worker.wait()) applyResult(*out);
      } else if (auto out = worker.poll()) {
        if (t > out->t_s + config.exploration_latency_s) ++late_results;
        applyResult(*out);
      }
    }
    if (scan_pending && !worker.busy()) {
      autonomy::ExplorationInput in;
      in.t_s = toSeconds(scan_msg.stamp());
      std::size_t dropped = 0;
      scanToWorld(scan_msg, est, in.points_W, in.origin_W, dropped);
      if (dropped > 0) rejectSample("lidar scan", std::to_string(dropped) + " non-finite or out-of-range points dropped");
      stack.onScan(in.t_s, in.points_W, in.origin_W);
      // On a dead-reckoned pose a scan still feeds the avoidance (its points
      // are placed consistently with the state flown) but is not mapped: the
      // map is built on navigation fixes only.
      if (est.dead_reckoned || est.attitude_predicted) {
        ++scans_not_mapped;
      } else {
        stack.fillExplorationRequest(in);
        worker.submit(std::move(in));
      }
      scan_pending = false;
    }

    const auto omega = stack.step(est);
    stack_stepped = true;
    command_out.step(step);
    command_out.stamp(stampOf(t));
    for (int i = 0; i < 8; ++i) command_out.omega_rad_s()[i] = omega[i];
    actuators_w.write(command_out);
    predictor.onCommand(t, omega);
    // Paced: how late the control loop ran. It answers the newest IMU sample,
    // so a flight process starved of CPU (a loaded test machine) shows as a
    // gap between answered stamps, during which the simulator held the last
    // rotor command, as ESCs do: a real-time run is only as good as this.
    if (clock->paced() && answered_ns != std::numeric_limits<long long>::min()) {
      const double gap_s = static_cast<double>(stamp_ns - answered_ns) * 1e-9;
      control_gap_max_s = std::max(control_gap_max_s, gap_s);
      if (gap_s > config.control_gap_report_s) {
        ++control_gaps;
        if (control_gaps <= 3 || control_gaps % 100 == 0)
          event("control_late", "no control step for " + fmt2(gap_s) + " s of mission time (" +
                                    std::to_string(control_gaps) + " such gaps): the last rotor command was held", true);
      }
    }
    answered_ns = stamp_ns;

    for (const auto& tr : stack.takeTransitions())
      event("phase", std::string(mission::toString(tr.from)) + " -> " + mission::toString(tr.to) + ": " + tr.reason);

    if (t >= next_status_t) {
      fillStatus(stack.status(), ++status_seq, status_out);
      status_w.write(status_out);
      next_status_t = t + config.status_period_s;
    }
    // The record ends with the mission: rows after it would depend on when
    // the processes are stopped, not on the flight (same-seed runs compare it).
    if (log && !end_reported && t >= next_log_t && stack.phase() != Phase::Idle) {
      log->record(stack.status());
      stack.clearControlExtremes();
      next_log_t = t + config.log_period_s;
    }
    if (log && t >= next_map_t && stack.phase() != Phase::Idle) {
      saveMap();
      next_map_t = t + config.map_save_period_s;
    }
    if (!end_reported && stack.missionEnded()) {
      end_reported = true;
      const auto s = stack.status();
      event("mission_end", std::string("mission over: ") + mission::toString(s.phase) + ", explored " +
                               std::to_string(static_cast<int>(s.explored_volume_m3)) + " m^3, " +
                               std::to_string(s.repositions) + " re-positions");
      finish();
      fillStatus(stack.status(), ++status_seq, status_out);
      status_w.write(status_out);
    }
    return true;
  }

  // Last resort, real time: without IMU samples (or without any state to
  // dead-reckon from) the control loop cannot run, not even the attitude
  // loop. Never fly on old data: command a gentle open-loop descent (all
  // rotors a little below hover) until they return. The outage is measured on
  // mission time, the clock the samples are stamped with: on the vehicle that
  // is the flight computer's own clock, so it is wall time; against a
  // simulator it is the simulator's clock, so a simulator that stalls (a
  // loaded test machine) stalls the outage with it instead of making the
  // vehicle fly open loop, which flipped it in a loaded real-time test.
  void watchEstimate() {
    if (!clock->paced() || !have_imu || !mission::isAirborne(stack.phase())) return;
    const auto now_s = clock->now_s();
    if (!now_s) return;
    const double since = *now_s - static_cast<double>(last_imu_ns) * 1e-9;
    if (since < config.state_timeout_s && nav.valid()) return;
    // Fixes still coming: flyPacedWithoutImu() flies on the predicted attitude.
    if (predictor.valid() && have_fix && *now_s - last_fix.t_s <= nav.config().fix_deadline_s) return;
    setLastResortDescent(since, true);  // airborne: checked above
    command_out.step(0);
    command_out.stamp(stampOf(est.t_s));
    actuators_w.write(command_out);
    predictor.onCommand(*now_s, toArray(command_out));
  }

  // Paced: without usable IMU samples (imu_predict_after_s of mission time)
  // nothing drives the control steps, so each new navigation fix does, on
  // the predicted attitude. Returns whether a step was flown.
  bool flyPacedWithoutImu() {
    if (lockstep() || !have_imu || !have_fix || !mission::isAirborne(stack.phase())) return false;
    if (last_state_ns <= answered_ns) return false;  // this fix has had its step
    const double t = last_fix.t_s;
    const double since = t - static_cast<double>(last_imu_ns) * 1e-9;
    if (since < config.imu_predict_after_s) return false;
    // A healthy IMU whose samples are only late (a loaded machine) keeps the
    // held command, as before; a failing one (rejected samples) or a silent
    // one (state_timeout_s) is flown on the prediction.
    if (!imu_failing && since < config.state_timeout_s) return false;
    if (!flyOnPredictedAttitude(t, since)) return false;
    ++steps_without_imu;
    flyStep(0, last_state_ns);
    return true;
  }

  void saveMap() {
    if (!log) return;
    const std::string path = config.log_dir + "/map.bt";
    const std::string tmp = path + ".tmp";
    // Write then rename: a reader never sees half a map.
    if (worker.withIdlePipeline([&](const autonomy::ExplorationPipeline& p) { return p.writeMap(tmp); }))
      std::filesystem::rename(tmp, path);
  }

  void finish() {
    if (!log) return;
    saveMap();
    std::ostringstream extra;
    auto d = worker.durations_ms();
    if (!d.empty()) {
      std::sort(d.begin(), d.end());
      extra << "exploration_steps: " << d.size() << "\n"
            << "exploration_step_ms_median: " << d[d.size() / 2] << "\n"
            << "exploration_step_ms_p95: " << d[d.size() * 95 / 100] << "\n"
            << "exploration_step_ms_max: " << d.back() << "\n";
      // Where the time went: the worker thread's CPU time of the step and of
      // each part (median, p95; the parts' medians need not add up to the step's).
      const auto stat = [&extra](const std::string& name, std::vector<double> v) {
        if (v.empty()) return;
        std::sort(v.begin(), v.end());
        extra << name << "_median: " << v[v.size() / 2] << "\n"
              << name << "_p95: " << v[v.size() * 95 / 100] << "\n";
      };
      stat("exploration_step_cpu_ms", worker.cpu_ms());
      const auto parts = worker.timings();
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
          << (stack.executionGate().config().stop_and_plan ? "stop_and_plan" : "plan_while_flying") << "\n"
          << "exploration_results_deferred: " << stack.executionGate().deferred() << "\n"
          << "late_exploration_results: " << late_results << "\n"
          << "control_gap_max_s: " << control_gap_max_s << "\n"
          << "control_gaps_over_" << static_cast<int>(std::lround(config.control_gap_report_s * 1000)) << "ms: "
          << control_gaps << "\n"
          << "scans_not_mapped_dead_reckoning: " << scans_not_mapped << "\n"
          << "navigation_fixes_ignored: " << nav.ignoredFixes() << "\n"
          << "steps_answered_without_imu: " << steps_without_imu << "\n"
          << "steps_flown_on_predicted_attitude: " << steps_predicted << "\n"
          << "nmpc_time_capped: " << stack.controller().nmpcStatistics().time_capped << "\n"
          << "goals_set_aside_no_progress: " << stalled_goals << "\n"
          << "planner_goal_searches: " << last_planner.goal_searches << "\n"
          << "planner_goal_repairs: " << last_planner.goal_repairs << "\n"
          << "planner_home_searches: " << last_planner.home_searches << "\n"
          << "planner_home_repairs: " << last_planner.home_repairs << "\n"
          << "planner_work_bound_hits: " << last_planner.cap_hits << " (goal " << last_planner.goal_cap_hits
          << ")\n"
          << "planner_layer_mb_max: " << last_planner.max_layer_bytes / 1e6 << "\n"
          << "planner_search_mb_max: " << last_planner.max_search_bytes / 1e6 << "\n";
    log->summary(stack.status(), extra.str());
  }

  int run(const std::atomic<bool>& stop) {
    spdlog::info("flight stack up on domain {}, {}", config.domain_id,
                 clock->known() ? "on the system clock" : "waiting for the simulator clock");
    while (!stop.load()) {
      node.wait(std::chrono::milliseconds(20));
      handleGround();
      takeVehicleSamples();
      for (;;) {
        if (readyToAnswer()) {
          if (!controlStep()) break;
        } else if (imuFailedStepDue()) {
          answerWithoutImu();
        } else {
          break;
        }
        takeVehicleSamples();
      }
      if (sim_stopped) {
        spdlog::info("simulator stopped: flight stack ends");
        break;
      }
      flyPacedWithoutImu();
      watchEstimate();
    }
    worker.wait();
    if (!end_reported) finish();
    fillStatus(stack.status(), ++status_seq, status_out);
    status_w.write(status_out);
    return 0;
  }
};

FlightNode::FlightNode(const FlightNodeConfig& config, std::shared_ptr<Clock> clock,
                       const autonomy::FlightStackConfig& stack,
                       const autonomy::ExplorationPipelineConfig& pipeline)
    : impl_(std::make_unique<Impl>(config, std::move(clock), stack, pipeline)) {}
FlightNode::~FlightNode() = default;
int FlightNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }

}  // namespace mcq::flight
