#include "app/flight_node.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <spdlog/spdlog.h>

#include "app/convert.hpp"
#include "app/exploration_worker.hpp"
#include "dds/node.hpp"
#include "tool/process_cpu.hpp"
#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mcq_viewPubSubTypes.h"

namespace mcq::flight {

namespace topics = dds::topics;
using mission::Phase;

namespace {
// The pipeline times its parts with the worker thread's CPU clock (record
// only): on a loaded machine wall time mostly measures waiting for a core.
onboard::OnboardConfig withStopwatches(onboard::OnboardConfig c) {
  c.exploration.wall_s = [] { return Clock::wall_s(); };
  c.exploration.cpu_s = [] { return ThreadJobRunner::threadCpu_s(); };
  return c;
}
autonomy::ExplorationPipelineConfig timed(autonomy::ExplorationPipelineConfig pc) {
  pc.stopwatch_s = [] { return ThreadJobRunner::threadCpu_s(); };
  return pc;
}
constexpr long long kNever = std::numeric_limits<long long>::min();
onboard::DownlinkStoreConfig storeConfig(const FlightNodeConfig& c) {
  onboard::DownlinkStoreConfig s;
  s.log_dir = c.onboard.recorder.log_dir;
  s.resume = c.recover.has_value();
  return s;
}
}  // namespace

struct FlightNode::Impl final : onboard::OnboardOutputs {
  FlightNodeConfig config;
  std::shared_ptr<Clock> clock;  // the one source of mission and wall time

  // ---- DDS entities: every reader and writer of the flight process --------
  dds::Node node;
  dds::Reader<msg::SimClock> clock_r;
  dds::Reader<msg::VehicleState> state_r;
  dds::Reader<msg::ImuSample> imu_r;
  std::optional<dds::Reader<msg::LidarScan>> scan_r;  // made when the clock's mode is known
  dds::Reader<msg::BatteryState> battery_r;
  dds::Reader<msg::MissionPlan> plan_r;
  dds::Reader<msg::MissionCommand> command_r;
  dds::Reader<msg::MapRequest> map_req_r;
  dds::Reader<msg::GroundHeartbeat> heartbeat_r;
  dds::Reader<msg::DownlinkRequest> downlink_req_r;
  dds::Writer<msg::ActuatorCommand> actuators_w;
  dds::Writer<msg::MissionStatus> status_w;
  dds::Writer<msg::Event> event_w;
  dds::Writer<msg::PlanAck> plan_ack_w;
  dds::Writer<msg::CommandAck> command_ack_w;
  dds::Writer<msg::MapChunk> map_chunk_w;
  dds::Writer<msg::DownlinkReply> downlink_w;
  dds::Writer<msg::FrontierSets> view_frontiers_w;
  dds::Writer<msg::PlannedPath> view_path_w;
  dds::Writer<msg::MapCells> view_map_w;

  // Scans are reliable in lockstep (the clock announces them and we wait for
  // them), best effort when paced; the reader follows the clock's mode.
  void makeScanReader() {
    scan_r.emplace(node.reader(lockstep() ? topics::kLidarLockstep : topics::kLidar));
    spdlog::info("time: {}", lockstep() ? "simulator, lockstep" : "paced (real time)");
  }
  // -------------------------------------------------------------------------

  ThreadJobRunner runner;  // the exploration job's thread
  // Every status and event sent, with its seq, for the ground to ask again
  // (store and forward). Before the onboard object: it stores what its
  // constructor may already report.
  onboard::DownlinkStore store;
  onboard::Onboard onboard;

  // Lockstep handshake: the newest accepted tick (step, announced scan and
  // battery) and the stamps of what came for it.
  bool have_tick = false;
  msg::SimClock tick;
  double last_tick_wall_s = 0.0;
  bool sim_stopped = false;
  bool have_state = false;
  std::uint64_t state_step = 0;
  long long last_state_ns = kNever;
  bool have_imu = false;
  std::uint64_t imu_step = 0;
  long long last_imu_ns = kNever;
  long long answered_ns = kNever;
  // The newest step whose IMU sample was refused for its content (a failed
  // sensor behind a live driver): the simulator still waits for its answer.
  std::uint64_t failed_imu_step = 0;
  long long failed_imu_ns = kNever;
  std::uint32_t last_scan_seq = 0;
  long long last_battery_ns = -1;
  std::uint64_t held_step = std::numeric_limits<std::uint64_t>::max();
  double last_held_status_wall_s = 0.0;
  bool holding = false;  // inside the lockstep hold's announcement: seq 0, not stored
  // Test-bench outages: whether the last status fell in one, and the stamp
  // of the first status sent after one whose echo a lockstep run waits for.
  bool last_status_cut = false;
  long long restore_echo_ns = -1;
  long long max_echo_ns = 0;
  std::uint32_t view_seq = 0;  // of the live view's copies

  // Scratch samples.
  msg::SimClock clock_in;
  msg::VehicleState state_in;
  msg::ImuSample imu_in;
  msg::LidarScan scan_in;
  msg::BatteryState battery_in;
  msg::MissionPlan plan_in;
  msg::MissionCommand command_in;
  msg::MapRequest map_req_in;
  msg::GroundHeartbeat heartbeat_in;
  msg::DownlinkRequest downlink_req_in;
  msg::ActuatorCommand command_out;
  msg::MissionStatus status_out;
  onboard::LidarScanSample scan_sample;

  Impl(const FlightNodeConfig& c, std::shared_ptr<Clock> clk, const autonomy::FlightStackConfig& sc,
       const autonomy::ExplorationPipelineConfig& pc)
      : config(c),
        clock(std::move(clk)),
        node("mcq_flight", c.domain_id, dds::topology::Process::Flight),
        clock_r(node.reader(topics::kClock)),
        state_r(node.reader(topics::kVehicleState)),
        imu_r(node.reader(topics::kImu)),
        battery_r(node.reader(topics::kBattery)),
        plan_r(node.reader(topics::kPlan)),
        command_r(node.reader(topics::kCommand)),
        map_req_r(node.reader(topics::kMapRequest)),
        heartbeat_r(node.reader(topics::kGroundHeartbeat)),
        downlink_req_r(node.reader(topics::kDownlinkRequest)),
        actuators_w(node.writer(topics::kActuators)),
        status_w(node.writer(topics::kStatus)),
        event_w(node.writer(topics::kFlightEvent)),
        plan_ack_w(node.writer(topics::kPlanAck)),
        command_ack_w(node.writer(topics::kCommandAck)),
        map_chunk_w(node.writer(topics::kMapChunk)),
        downlink_w(node.writer(topics::kDownlinkReply)),
        view_frontiers_w(node.writer(topics::kViewFrontiers)),
        view_path_w(node.writer(topics::kViewPath)),
        view_map_w(node.writer(topics::kViewMap)),
        store(storeConfig(c)),
        onboard(withStopwatches(c.onboard), sc, timed(pc), runner, *this) {
    if (clock->known()) makeScanReader();
    if (config.recover) {
      const auto& cp = config.recover->checkpoint;
      store.continueAfter(cp.last_status_seq, cp.last_event_seq);
      onboard.restore(*config.recover);
      spdlog::info("recovered from {} (checkpoint {}, t = {:.2f} s, phase {}); statuses go on after seq {}, events after {}",
                   config.recover->map_path.empty() ? std::string("a checkpoint without a map") : config.recover->map_path,
                   cp.number, cp.t_s, mission::toString(onboard.phase()), store.lastStatusSent(), store.lastEventSent());
    }
  }
  ~Impl() override { runner.wait(); }
  std::uint32_t lastStatusSeq() const override { return store.lastStatusSent(); }
  std::uint32_t lastEventSeq() const override { return store.lastEventSent(); }

  // Mission time. Before the clock is known (nothing heard yet) events and
  // acknowledgements carry the last estimate's stamp (0 before any).
  double now_s() const { return clock->now_s().value_or(onboard.estimateTime_s()); }
  bool lockstep() const { return !clock->paced(); }

  // ---- onboard outputs -> DDS ------------------------------------------------
  void rotors(std::uint64_t step, double t_s, const onboard::Rotors& omega) override {
    command_out.step(step);
    command_out.stamp(stampOf(t_s));
    for (std::size_t i = 0; i < 8; ++i) command_out.omega_rad_s()[i] = omega[i];
    // Once the mission is over (down, rotors off, logs and map written) no
    // further step is needed: the lockstep simulator holds its clock, so the
    // run's records end at this step on any machine.
    command_out.release(onboard.missionOver());
    actuators_w.write(command_out);
  }
  void status(const autonomy::FlightStatus& s) override {
    const std::uint64_t refused = onboard.refusedCommands();
    // The hold's announcements re-publish the held state while the operator
    // gets ready: how many there are depends on wall time, so they are not
    // numbered (seq 0) and not stored; the mission's statuses are 1, 2, ...
    const std::uint32_t seq = holding ? 0 : store.addStatus(s, refused);
    const bool cut = cutAt(s.t_s);
    if (!cut && last_status_cut && onboard.groundLink().lost()) restore_echo_ns = stampOf(s.t_s).t_ns();
    last_status_cut = cut;
    if (cut) return;  // the link is cut: kept on board, asked for later
    toStatusMsg(s, seq, refused, status_out);
    status_w.write(status_out);
  }
  bool cutAt(double t_s) const {
    for (const auto& o : config.link_outages)
      if (t_s >= o.at_s && t_s < o.at_s + o.for_s) return true;
    return false;
  }
  static void toStatusMsg(const autonomy::FlightStatus& s, std::uint32_t seq, std::uint64_t refused,
                          msg::MissionStatus& m) {
    fillStatus(s, seq, m);
    m.refused_commands(static_cast<std::uint32_t>(refused));
  }
  static msg::Event toEventMsg(std::uint32_t seq, double t_s, const std::string& code, const std::string& text,
                               bool warning) {
    msg::Event m;
    m.stamp(stampOf(t_s));
    m.seq(seq);
    m.source("flight");
    m.severity(warning ? msg::SEVERITY_WARNING : msg::SEVERITY_INFO);
    m.code(code);
    m.text(text);
    return m;
  }
  void event(const onboard::OnboardEvent& e) override {
    const std::uint32_t seq = store.addEvent(e.t_s, e.code, e.text, e.warning);
    if (cutAt(e.t_s)) {
      spdlog::info("{} (not sent: ground link cut): {}", e.code, e.text);
      return;
    }
    msg::Event m = toEventMsg(seq, e.t_s, e.code, e.text, e.warning);
    event_w.write(m);
    if (e.warning) spdlog::warn("{}: {}", e.code, e.text);
    else spdlog::info("{}: {}", e.code, e.text);
  }

  // The live view's copies of the exploration step (docs/foxglove.md).
  static msg::Point3f point3f(const Eigen::Vector3f& p) {
    msg::Point3f q;
    q.x(p.x());
    q.y(p.y());
    q.z(p.z());
    return q;
  }
  void view(const autonomy::ExplorationOutput& step) override {
    const auto& v = *step.view;
    const auto stamp = stampOf(step.t_s);
    ++view_seq;
    msg::FrontierSets f;
    f.stamp(stamp);
    f.seq(view_seq);
    f.direct_count(static_cast<std::uint32_t>(v.direct_count));
    f.indirect_count(static_cast<std::uint32_t>(v.indirect_count));
    for (const auto& p : v.direct_W) f.direct_W().push_back(point3f(p));
    for (const auto& p : v.indirect_W) f.indirect_W().push_back(point3f(p));
    view_frontiers_w.write(f);

    msg::PlannedPath path;
    path.stamp(stamp);
    path.seq(view_seq);
    path.goal_valid(step.kind != autonomy::GoalKind::None);
    path.goal_W(dds::vec3ToMsg(step.goal_W));
    path.goal_kind(step.kind == autonomy::GoalKind::None ? "" : autonomy::toString(step.kind));
    const std::size_t n = std::min<std::size_t>(step.path_W.size(), autonomy::ExplorationView::kMaxPoints);
    for (std::size_t i = 0; i < n; ++i) path.path_W().push_back(point3f(step.path_W[i].cast<float>()));
    view_path_w.write(path);

    msg::MapCells map;
    map.stamp(stamp);
    map.seq(view_seq);
    map.cell_size_m(v.cube_m);
    map.total(static_cast<std::uint32_t>(v.occupied_count));
    map.centres_W().reserve(v.occupied_W.size());
    for (const auto& p : v.occupied_W) map.centres_W().push_back(point3f(p));
    view_map_w.write(map);
  }

  // ---- ground side ---------------------------------------------------------
  void handleGround() {
    while (plan_r.take(plan_in)) {
      const auto d = onboard.offerPlan(toPlan(plan_in), now_s());
      msg::PlanAck ack;
      ack.stamp(stampOf(now_s()));
      ack.plan_id(plan_in.plan_id());
      ack.version(plan_in.version());
      ack.accepted(d.accepted);
      ack.reason(d.reason);
      plan_ack_w.write(ack);
    }
    // Commands wait for the first control step: they are decided on the
    // vehicle's state (a start before it would be refused for no reason the
    // operator can act on); the ground's timeout still bounds the wait.
    while (onboard.stepped() && command_r.take(command_in)) {
      msg::CommandAck ack;
      ack.stamp(stampOf(now_s()));
      ack.command_id(command_in.command_id());
      ack.issuer(command_in.issuer());
      ack.kind(command_in.kind());
      if (const auto c = toCommandEnvelope(command_in)) {
        const auto d = onboard.command(*c, now_s());
        ack.accepted(d.accepted);
        ack.reason(d.reason);
      } else {
        ack.accepted(false);
        ack.reason("unknown command kind " + std::to_string(static_cast<int>(command_in.kind())));
      }
      command_ack_w.write(ack);
    }
    while (map_req_r.take(map_req_in)) serveMap(map_req_in);
    takeHeartbeats();
    while (downlink_req_r.take(downlink_req_in)) serveDownlink(downlink_req_in);
  }

  // The ground's heartbeats: the link watch's proof is the flight status
  // stamp they echo (mission time), never their arrival time.
  void takeHeartbeats() {
    while (heartbeat_r.take(heartbeat_in)) {
      const long long echo = heartbeat_in.echo_t_ns();
      const auto now = clock->now_s();
      if (echo < 0) {
        reject("ground heartbeat", "negative echoed stamp");
        continue;
      }
      if (now && static_cast<double>(echo) * 1e-9 > *now + 1.0) {
        reject("ground heartbeat", "echoed stamp ahead of the mission clock");
        continue;
      }
      if (echo > 0) onboard.onGroundHeartbeat(static_cast<double>(echo) * 1e-9);
      max_echo_ns = std::max(max_echo_ns, echo);
    }
  }

  // Store and forward: the stored statuses or events of the asked range, in
  // replies of at most 100 samples (at least one reply, which says what is
  // stored when nothing of the range is).
  void serveDownlink(const msg::DownlinkRequest& req) {
    if (cutAt(now_s())) return;  // not heard: the ground asks again
    const bool status_stream = req.stream() == msg::DOWNLINK_STATUS;
    if ((!status_stream && req.stream() != msg::DOWNLINK_EVENTS) || req.first_seq() < 1 ||
        req.last_seq() < req.first_seq()) {
      reject("downlink request", "bad stream or range");
      return;
    }
    constexpr std::size_t kPerReply = 100;
    msg::DownlinkReply r;
    r.request_id(req.request_id());
    r.issuer(req.issuer());
    r.stream(req.stream());
    if (status_stream) {
      const auto items = store.statuses(req.first_seq(), req.last_seq(), std::numeric_limits<std::size_t>::max());
      const auto count = static_cast<std::uint32_t>(std::max<std::size_t>(1, (items.size() + kPerReply - 1) / kPerReply));
      r.first_stored_seq(store.firstStatusSeq());
      r.last_stored_seq(store.lastStatusSeq());
      r.count(count);
      for (std::uint32_t i = 0; i < count; ++i) {
        r.index(i);
        r.statuses().clear();
        for (std::size_t k = i * kPerReply; k < std::min(items.size(), (i + 1) * kPerReply); ++k) {
          msg::MissionStatus m;
          toStatusMsg(items[k]->status, items[k]->seq, items[k]->refused_commands, m);
          r.statuses().push_back(std::move(m));
        }
        downlink_w.write(r);
      }
    } else {
      const auto items = store.events(req.first_seq(), req.last_seq(), std::numeric_limits<std::size_t>::max());
      const auto count = static_cast<std::uint32_t>(std::max<std::size_t>(1, (items.size() + kPerReply - 1) / kPerReply));
      r.first_stored_seq(store.firstEventSeq());
      r.last_stored_seq(store.lastEventSeq());
      r.count(count);
      for (std::uint32_t i = 0; i < count; ++i) {
        r.index(i);
        r.events().clear();
        for (std::size_t k = i * kPerReply; k < std::min(items.size(), (i + 1) * kPerReply); ++k) {
          const auto& e = *items[k];
          r.events().push_back(toEventMsg(e.seq, e.t_s, e.code, e.text, e.warning));
        }
        downlink_w.write(r);
      }
    }
  }

  // Lockstep: at the step where the link watch would declare the link lost,
  // the heartbeat that may prove it is given up to link_wait_wall_s of wall
  // time to arrive, so a live but busy ground never makes a loss (and a
  // lockstep run stays the same for a seed); a silent ground is declared
  // lost at that same step, only later in wall time.
  // Lockstep, after a test-bench outage: the first status sent after it is
  // echoed before the next step, so the link's return is judged at that
  // step in every run.
  void awaitRestoreEcho(const std::atomic<bool>& stop) {
    if (!lockstep() || restore_echo_ns < 0) return;
    const double w0 = Clock::wall_s();
    while (max_echo_ns < restore_echo_ns && !stop.load() && Clock::wall_s() - w0 < config.link_wait_wall_s) {
      node.wait(std::chrono::milliseconds(20));
      takeHeartbeats();
    }
    restore_echo_ns = -1;
  }

  void awaitGroundLink(double t_s, const std::atomic<bool>& stop) {
    if (!lockstep() || !onboard.groundLinkLossDue(t_s)) return;
    const double w0 = Clock::wall_s();
    while (onboard.groundLinkLossDue(t_s) && !stop.load() && Clock::wall_s() - w0 < config.link_wait_wall_s) {
      node.wait(std::chrono::milliseconds(20));
      takeHeartbeats();
    }
    // How much the link held the mission up (flight/machine.txt): a delayed
    // link paces a lockstep run (docs/ground-link.md).
    const double waited = Clock::wall_s() - w0;
    ++link_waits.count;
    link_waits.total_wall_s += waited;
    link_waits.longest_wall_s = std::max(link_waits.longest_wall_s, waited);
    if (onboard.groundLinkLossDue(t_s)) ++link_waits.given_up;
  }
  struct LinkWaits {
    std::uint64_t count = 0, given_up = 0;
    double total_wall_s = 0.0, longest_wall_s = 0.0;
  };
  LinkWaits link_waits;

  void serveMap(const msg::MapRequest& req) {
    const std::string tmp = std::filesystem::temp_directory_path() /
                            ("mcq_map_" + std::to_string(::getpid()) + ".bt");
    const bool ok = onboard.writeMap(tmp);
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
      c.resolution_m(onboard.mapResolution_m());
      const std::size_t b = i * kChunk, e = std::min(bytes.size(), b + kChunk);
      c.data().assign(bytes.begin() + static_cast<long>(b), bytes.begin() + static_cast<long>(e));
      map_chunk_w.write(c);
    }
    onboard.report("map_sent", std::to_string(bytes.size()) + " bytes to " + req.issuer(), !ok, now_s());
  }

  // ---- vehicle side: every sample checked, converted, handed onboard -------
  void reject(const std::string& topic, const std::string& why) { onboard.rejectSample(topic, why, now_s()); }

  void takeVehicleSamples() {
    while (battery_r.take(battery_in)) {
      autonomy::BatteryReading b;
      if (auto why = toBattery(battery_in, b)) reject("battery", *why);
      else onboard.onBattery(b);
      last_battery_ns = std::max<long long>(last_battery_ns, battery_in.stamp().t_ns());
    }
    while (clock_r.take(clock_in)) {
      if (auto why = tickProblem(clock_in)) {
        reject("simulator clock", *why);
        continue;
      }
      if (auto why = clock->onSimTick({clock_in.step(), clock_in.stamp().t_ns(), clock_in.lockstep()});
          !why.empty()) {
        reject("simulator clock", why);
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
        reject("vehicle state", *why);
        continue;
      }
      const long long t_ns = state_in.stamp().t_ns();
      if (t_ns == last_state_ns) continue;  // a repeat of the same step
      if (auto why = t_ns < last_state_ns ? std::optional<std::string>("stamp goes backwards")
                                          : stepTimeProblem(state_in.step(), t_ns)) {
        reject("vehicle state", *why);
        continue;
      }
      last_state_ns = t_ns;
      if (!onboard.onFix({e.t_s, e.p_W, e.v_W}, now_s())) continue;  // too old: refused onboard
      state_step = state_in.step();
      have_state = true;
    }
    while (imu_r.take(imu_in)) {
      control::ImuReading r;
      const long long t_ns = imu_in.stamp().t_ns();
      if (auto why = toImu(imu_in, r)) {
        reject("imu", *why);
        onboard.onImuRefused();
        // Its step and stamp still say a step happened (when they are sound).
        if (lockstep() && have_tick && t_ns > last_imu_ns && t_ns > failed_imu_ns &&
            !stepTimeProblem(imu_in.step(), t_ns)) {
          failed_imu_step = imu_in.step();
          failed_imu_ns = t_ns;
        }
        continue;
      }
      if (t_ns == last_imu_ns) continue;  // a repeat of the same step
      if (auto why = t_ns < last_imu_ns ? std::optional<std::string>("stamp goes backwards")
                                        : stepTimeProblem(imu_in.step(), t_ns)) {
        reject("imu", *why);
        continue;
      }
      last_imu_ns = t_ns;
      imu_step = imu_in.step();
      have_imu = true;
      onboard.onImu(r, now_s());
    }
    if (!scan_r) return;
    while (scan_r->take(scan_in)) {
      std::optional<std::string> why = checkScan(scan_in);
      if (!why) why = scanTimeProblem(scan_in);
      if (!why && scan_in.seq() == last_scan_seq) continue;  // a repeat
      if (!why && scan_in.seq() < last_scan_seq) why = "sequence number goes backwards";
      if (!why) why = scanSeqProblem(scan_in);
      if (why) {
        reject("lidar scan", *why);
        continue;
      }
      last_scan_seq = scan_in.seq();
      toScanSample(scan_in, scan_sample);
      onboard.onScan(scan_sample);
    }
  }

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

  // ---- lockstep handshake ----------------------------------------------------
  // Lockstep: everything the simulator published for `step` is in (the state
  // if the clock says one was published, the announced scan and battery
  // sample), or a run would depend on which topic's sample arrived first.
  bool restOfStepIn(std::uint64_t step) const {
    const bool state_there = !tick.state_published() || (have_state && state_step == step);
    return state_there && last_scan_seq >= tick.scan_seq() && last_battery_ns >= tick.battery_t_ns();
  }
  // A step is answered on a new IMU sample, once a navigation fix has ever
  // been had (nothing to dead-reckon from before).
  bool readyToAnswer() const {
    if (!have_imu || last_imu_ns <= answered_ns || !onboard.ready()) return false;
    return !lockstep() || (have_tick && tick.step() == imu_step && restOfStepIn(imu_step));
  }
  // Lockstep: this step's IMU sample came but was refused.
  bool imuFailedStepDue() const {
    if (!lockstep() || !have_tick || failed_imu_ns <= answered_ns || failed_imu_ns <= last_imu_ns) return false;
    if (tick.step() != failed_imu_step) return false;
    if (holdsForStart()) return false;  // the start is waited for
    return restOfStepIn(failed_imu_step);
  }
  // Lockstep: the simulation waits at its first step until the mission is
  // started, so every run starts its mission at the same simulated instant
  // and a seed gives the same run, whenever the operator's commands arrive.
  bool holdsForStart() const { return lockstep() && config.hold_until_start && onboard.phase() == Phase::Idle; }

  onboard::StepRequest request(std::uint64_t step, long long stamp_ns) const {
    return {step, stamp_ns, now_s(), lockstep()};
  }

  // The step on the IMU sample just taken; false when it is held.
  bool answerImuStep() {
    if (holdsForStart()) {
      // The held step is re-announced twice a (wall) second so the ground
      // sees a live vehicle while the simulation waits.
      const double wall = Clock::wall_s();
      const bool announce = held_step != imu_step || wall - last_held_status_wall_s > 0.5;
      holding = true;
      onboard.holdStep(announce, now_s());
      holding = false;
      if (announce) {
        held_step = imu_step;
        last_held_status_wall_s = wall;
      }
      return false;
    }
    onboard.step(request(imu_step, last_imu_ns));
    answered_ns = last_imu_ns;
    return true;
  }

  // Where the loop's time went (appended to <log dir>/machine.txt at the
  // end): waiting for samples, taking them, and the control steps (wall time
  // includes a lockstep wait for an exploration result that is due; the
  // thread's CPU time does not).
  struct LoopTimes {
    double wait_wall_s = 0.0, take_wall_s = 0.0, take_cpu_s = 0.0, step_wall_s = 0.0, step_cpu_s = 0.0;
    std::uint64_t steps = 0;
  };
  LoopTimes loop_times;
  template <class F>
  void timeInto(double& wall_s, double& cpu_s, F&& f) {
    const double w0 = Clock::wall_s(), c0 = ThreadJobRunner::threadCpu_s();
    f();
    wall_s += Clock::wall_s() - w0;
    cpu_s += ThreadJobRunner::threadCpu_s() - c0;
  }
  void writeLoopTimes(double wall_s) const {
    const std::string& dir = config.onboard.recorder.log_dir;
    if (dir.empty()) return;
    const double cpu_s = tool::processCpu_s();
    const LoopTimes& t = loop_times;
    std::ofstream(dir + "/machine.txt", std::ios::app)
        << "# the flight process's loop, s\n"
        << "wall_s: " << wall_s << "\n"
        << "process_cpu_s: " << cpu_s << "\n"
        << "control_steps: " << t.steps << "\n"
        << "loop_wait_for_samples_wall_s: " << t.wait_wall_s << "\n"
        << "loop_take_samples_wall_s: " << t.take_wall_s << "\n"
        << "loop_take_samples_cpu_s: " << t.take_cpu_s << "\n"
        << "loop_control_steps_wall_s: " << t.step_wall_s << "\n"
        << "loop_control_steps_cpu_s: " << t.step_cpu_s << "\n"
        << "# lockstep steps held for the ground's heartbeat (limit " << config.link_wait_wall_s << " s a step)\n"
        << "link_waits: " << link_waits.count << "\n"
        << "link_waits_given_up: " << link_waits.given_up << "\n"
        << "link_wait_wall_s: " << link_waits.total_wall_s << "\n"
        << "link_wait_longest_wall_s: " << link_waits.longest_wall_s << "\n";
  }

  int run(const std::atomic<bool>& stop) {
    spdlog::info("flight stack up on domain {}, {}", config.domain_id,
                 clock->known() ? "on the system clock" : "waiting for the simulator clock");
    const double wall0 = Clock::wall_s();
    LoopTimes& lt = loop_times;
    const auto take = [&] {
      handleGround();
      takeVehicleSamples();
    };
    while (!stop.load()) {
      const double w0 = Clock::wall_s();
      node.wait(std::chrono::milliseconds(20));
      lt.wait_wall_s += Clock::wall_s() - w0;
      timeInto(lt.take_wall_s, lt.take_cpu_s, take);
      for (;;) {
        if (readyToAnswer()) {
          if (!holdsForStart()) awaitGroundLink(static_cast<double>(last_imu_ns) * 1e-9, stop);
          bool answered = false;
          timeInto(lt.step_wall_s, lt.step_cpu_s, [&] { answered = answerImuStep(); });
          if (!answered) break;
          ++lt.steps;
          awaitRestoreEcho(stop);
        } else if (imuFailedStepDue()) {
          awaitGroundLink(static_cast<double>(failed_imu_ns) * 1e-9, stop);
          timeInto(lt.step_wall_s, lt.step_cpu_s, [&] {
            onboard.stepWithoutImu(static_cast<double>(failed_imu_ns) * 1e-9,
                                   request(failed_imu_step, failed_imu_ns));
          });
          ++lt.steps;
          answered_ns = failed_imu_ns;
        } else {
          break;
        }
        timeInto(lt.take_wall_s, lt.take_cpu_s, [&] { takeVehicleSamples(); });
      }
      if (sim_stopped) {
        spdlog::info("simulator stopped: flight stack ends");
        break;
      }
      // Paced: without usable IMU samples each new navigation fix drives a
      // step on the predicted attitude; the last resort between samples.
      if (!lockstep() && last_state_ns > answered_ns && onboard.stepOnNewFix(request(0, last_state_ns)))
        answered_ns = last_state_ns;
      if (!lockstep())
        if (const auto now = clock->now_s()) onboard.watch(*now);
    }
    onboard.shutdown(now_s());
    writeLoopTimes(Clock::wall_s() - wall0);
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
