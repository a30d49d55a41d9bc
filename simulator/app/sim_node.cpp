#include "app/sim_node.hpp"


#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

#include "app/convert.hpp"
#include "dds/node.hpp"
#include "tool/process_cpu.hpp"
#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"

namespace mcq::sim {

using Clock = std::chrono::steady_clock;
namespace topics = dds::topics;

struct SimNode::Impl {
  SimNodeConfig config;
  std::unique_ptr<Simulation> sim;
  dds::Node node;
  dds::Writer<msg::SimClock> clock_w;
  dds::Writer<msg::ImuSample> imu_w;
  dds::Writer<msg::VehicleState> state_w;
  dds::Writer<msg::LidarScan> scan_w;
  dds::Writer<msg::BatteryState> battery_w;
  dds::Writer<msg::Event> event_w;
  dds::Reader<msg::ActuatorCommand> command_r;

  msg::SimClock clock_msg;
  msg::ImuSample imu_msg;
  msg::VehicleState state_msg;
  msg::LidarScan scan_msg;
  msg::BatteryState battery_msg;
  msg::ActuatorCommand command_msg;
  std::uint32_t event_seq = 0;
  long long last_battery_ns = -1;
  std::uint64_t rejected_samples = 0;
  std::ofstream truth_csv;
  std::optional<std::uint64_t> truth_step;  // step of the last truth row
  bool released = false;                    // lockstep: the flight asked for no further step
  bool scan_written = false;                // scan_msg holds the newest scan published
  std::uint64_t reoffers = 0;               // steps re-offered to a reader that joined late
  // Real time: gaps in the rotor commands (SimNodeConfig::command_stale_s).
  bool have_command = false;
  double last_command_t_s = 0.0;
  bool stale = false;
  std::uint64_t stale_gaps = 0;
  // Where the wall time went (machine.txt): publishing, the wait for the
  // flight's command (the first step's, until the start, apart), the hold.
  double publish_wall_s = 0.0, wait_wall_s = 0.0, start_wait_wall_s = 0.0, hold_wall_s = 0.0;

  Impl(const SimNodeConfig& c, std::unique_ptr<Simulation> s)
      : config(c),
        sim(std::move(s)),
        node("mcq_sim", c.domain_id, dds::topology::Process::Sim),
        clock_w(node.writer(topics::kClock)),
        imu_w(node.writer(topics::kImu)),
        state_w(node.writer(topics::kVehicleState)),
        scan_w(node.writer(c.lockstep ? topics::kLidarLockstep : topics::kLidar)),
        battery_w(node.writer(topics::kBattery)),
        event_w(node.writer(topics::kSimEvent)),
        command_r(node.reader(topics::kActuators)) {
    if (!config.record_dir.empty()) {
      truth_csv.open(config.record_dir + "/sim_truth.csv");
      if (!truth_csv) throw std::runtime_error("cannot write " + config.record_dir + "/sim_truth.csv");
      truth_csv << "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,wx_rad_s,wy_rad_s,wz_rad_s,"
                   "soc,energy_used_J,power_W,in_contact,collisions\n";
    }
  }

  void publishEvents() {
    for (const auto& ev : sim->takeEvents()) {
      if (ev.error) spdlog::warn("[{:.2f}s] {}: {}", ev.t_s, ev.code, ev.text);
      msg::Event m;
      fillEvent(ev, static_cast<std::int64_t>(std::llround(ev.t_s * 1e9)), ++event_seq, m);
      event_w.write(m);
    }
  }

  void publishStep() {
    // The IMU every step; the navigation estimate unless a fault withholds
    // it (the clock says which, so lockstep never waits for a missing one).
    fillImu(*sim, imu_msg);
    imu_w.write(imu_msg);
    if (sim->estimateAvailable()) {
      fillState(*sim, state_msg);
      state_w.write(state_msg);
    }
    if (sim->scanDue()) {
      fillScan(*sim, scan_msg);
      scan_w.write(scan_msg);
      scan_written = true;
    }
    if (sim->batteryDue()) {
      fillBattery(*sim, battery_msg);
      battery_w.write(battery_msg);
      last_battery_ns = sim->time_ns();
      recordTruth();
    }
    publishEvents();
    publishClock(true);
  }

  void publishClock(bool running) {
    clock_msg.step(sim->step());
    clock_msg.stamp(stampNs(sim->time_ns()));
    clock_msg.dt_ns(static_cast<long long>(std::llround(sim->config().dt_s * 1e9)));
    clock_msg.lockstep(config.lockstep);
    clock_msg.scan_seq(sim->scanSeq());
    clock_msg.battery_t_ns(last_battery_ns);
    clock_msg.state_published(sim->estimateAvailable());
    clock_msg.running(running);
    clock_w.write(clock_msg);
  }

  void recordTruth() {
    if (!truth_csv) return;
    // A step re-offered while the first command is awaited is one row.
    if (truth_step == sim->step()) return;
    truth_step = sim->step();
    const auto& s = sim->truth();
    const auto& e = sim->energy();
    truth_csv << sim->time_s() << ',' << s.p_W.x() << ',' << s.p_W.y() << ',' << s.p_W.z() << ','
              << s.v_W.x() << ',' << s.v_W.y() << ',' << s.v_W.z() << ',' << s.q_WB.w() << ','
              << s.q_WB.x() << ',' << s.q_WB.y() << ',' << s.q_WB.z() << ',' << s.w_B.x() << ','
              << s.w_B.y() << ',' << s.w_B.z() << ',' << e.soc << ',' << e.energy_used_J << ','
              << e.total_power_W << ',' << (sim->inContact() ? 1 : 0) << ',' << sim->collisions()
              << '\n';
    truth_csv.flush();
  }

  // A command is used only if it is for this step (lockstep) and finite.
  bool validCommand(const msg::ActuatorCommand& c) const {
    for (double w : c.omega_rad_s())
      if (!std::isfinite(w) || w < 0.0 || w > 1e4) return false;
    return true;
  }

  void applyCommand(const msg::ActuatorCommand& c) {
    std::array<double, 8> omega{};
    for (int i = 0; i < 8; ++i) omega[i] = c.omega_rad_s()[i];
    sim->applyCommand(omega);
    have_command = true;
    last_command_t_s = sim->time_s();
  }

  void publishSimEvent(const char* code, const std::string& text, bool error) {
    if (error) spdlog::warn("[{:.2f}s] {}: {}", sim->time_s(), code, text);
    else spdlog::info("[{:.2f}s] {}: {}", sim->time_s(), code, text);
    SimEvent ev{sim->time_s(), code, text, error};
    msg::Event m;
    fillEvent(ev, sim->time_ns(), ++event_seq, m);
    event_w.write(m);
  }

  // Real time, after the step's commands were taken: a gap in the commands
  // longer than command_stale_s is reported once, and its end. The rotors
  // hold the last command meanwhile (as ESCs do): the vehicle is not
  // controlled, which is what a real-time restart of the flight costs
  // (docs/restart.md).
  void watchCommands(bool commanded) {
    if (commanded) {
      if (stale) {
        char b[64];
        std::snprintf(b, sizeof b, "rotor commands again after %.2f s", sim->time_s() - last_command_t_s);
        publishSimEvent("rotor_commands_resumed", b, false);
      }
      stale = false;
      return;
    }
    const double limit = config.command_stale_s;
    if (!have_command || stale || limit <= 0.0 || sim->time_s() - last_command_t_s < limit) return;
    stale = true;
    ++stale_gaps;
    char b[96];
    std::snprintf(b, sizeof b, "no rotor command for %.2f s: the rotors hold the last command", limit);
    publishSimEvent("rotor_commands_stale", std::string(b) + ", the vehicle is not controlled", true);
  }

  void reject(const char* why) {
    ++rejected_samples;
    spdlog::warn("actuator command rejected: {} (rejected so far: {})", why, rejected_samples);
    SimEvent ev{sim->time_s(), "command_rejected", why, true};
    msg::Event m;
    fillEvent(ev, sim->time_ns(), ++event_seq, m);
    event_w.write(m);
  }

  // Readers matched so far by the writers of a step's samples.
  int readersSeen() const {
    return clock_w.matchedTotal() + imu_w.matchedTotal() + state_w.matchedTotal() + scan_w.matchedTotal();
  }

  // Lockstep: the step's samples again, as they were published, for a reader
  // that matched after them (a restarted flight: its readers are volatile,
  // so nothing written before they matched reaches it). The clock says
  // which scan and battery sample belong to the step: the newest scan goes
  // with it (the battery topic is transient-local: a late reader has it).
  // The flight ignores what it already has (same stamps, same scan seq).
  void reofferStep() {
    imu_w.write(imu_msg);
    if (sim->estimateAvailable()) state_w.write(state_msg);
    if (scan_written) scan_w.write(scan_msg);
    publishClock(true);
    ++reoffers;
  }

  // Lockstep: wait for the command answering this step.
  // Returns 0 to go on, 1 to stop quietly, 3 on a stall.
  int awaitCommand(const std::atomic<bool>& stop, bool first) {
    const auto start = Clock::now();
    auto last_note = start;
    const std::uint64_t want = sim->step();
    int readers = readersSeen();
    // A flight stack that is there but never matches (dds/node.hpp, rejoin).
    dds::RejoinWatch rejoin_watch(std::chrono::milliseconds(static_cast<long long>(config.rejoin_after_s * 1000.0)));
    while (!stop.load()) {
      if (config.rejoin_after_s > 0.0 && rejoin_watch.due(command_r.matched() > 0)) {
        node.rejoin();
        readers = readersSeen();  // the new writers' matches count from 0: each offers the step again
        spdlog::warn("no flight stack's command reader matched for {:.0f} s while step {} waits: joined the DDS "
                     "domain again ({} so far)",
                     config.rejoin_after_s, want, node.rejoins());
        if (first) publishStep();
      }
      while (command_r.take(command_msg)) {
        if (command_msg.step() < want) continue;  // an old answer
        if (command_msg.step() > want) {
          reject("command for a future step");
          continue;
        }
        if (!validCommand(command_msg)) {
          reject("non-finite, negative or absurd rotor speed");
          return 0;  // keep the previous command: the step goes on
        }
        applyCommand(command_msg);
        released = command_msg.release();
        return 0;
      }
      node.wait(std::chrono::milliseconds(50));
      const auto now = Clock::now();
      const double waited = std::chrono::duration<double>(now - start).count();
      if (first && config.first_command_timeout_s > 0 && waited > config.first_command_timeout_s) {
        spdlog::error("no flight stack answered within {:.0f} s", config.first_command_timeout_s);
        return 3;
      }
      if (!first && waited > config.stall_timeout_s) {
        spdlog::error("lockstep stalled: no command for step {} within {:.0f} s", want,
                      config.stall_timeout_s);
        return 3;
      }
      if (std::chrono::duration<double>(now - last_note).count() > 10.0) {
        spdlog::info("waiting for the flight stack's command for step {} ({} matched)", want,
                     command_r.matched());
        last_note = now;
      }
      // Re-publish the clock so a peer that joined late sees where we are.
      if (first) publishStep();
      // A reader that joined while we wait (a restarted flight re-joining
      // the run) gets this step, so it can answer it. Each of its readers
      // matches on its own (the flight makes its scan reader once it has
      // the clock): the step goes again at each new match.
      if (const int now_seen = readersSeen(); now_seen != readers) {
        readers = now_seen;
        if (!first) {
          spdlog::info("a reader joined while step {} waits for its command: the step is offered again", want);
          reofferStep();
        }
      }
    }
    return 1;
  }

  // The flight released the lockstep (its mission is over): the clock stays
  // at this step, the participants stay up (the ground may still fetch the
  // map), and the run ends when the process is stopped.
  void holdUntilStopped(const std::atomic<bool>& stop) {
    spdlog::info("the flight stack released the lockstep at step {} (t = {:.2f} s): holding until stopped",
                 sim->step(), sim->time_s());
    while (!stop.load()) node.wait(std::chrono::milliseconds(100));
  }

  // <record dir>/machine.txt: where the wall time went, stage by stage (the
  // simulation's stages on its stopwatch, publishing and the wait for the
  // flight's commands here), and the process's CPU time. Of the machine,
  // not of the mission.
  void writeMachine(double wall_s) const {
    if (config.record_dir.empty()) return;
    std::ofstream out(config.record_dir + "/machine.txt");
    const auto& t = sim->stageTimes();
    const double cpu_s = tool::processCpu_s();
    const double staged = t.dynamics_s + t.contact_s + t.outputs_s + t.lidar_s + publish_wall_s + wait_wall_s +
                          start_wait_wall_s + hold_wall_s;
    out << "# of the machine, not of the mission: the simulator's wall time by stage, s\n"
        << "simulated_s: " << sim->time_s() << "\n"
        << "steps: " << t.steps << "\n"
        << "scans: " << t.scans << "\n"
        << "wall_s: " << wall_s << "\n"
        << "process_cpu_s: " << cpu_s << "\n"
        << "stage_dynamics_wall_s: " << t.dynamics_s << "\n"
        << "stage_contact_wall_s: " << t.contact_s << "\n"
        << "stage_outputs_wall_s: " << t.outputs_s << "\n"
        << "stage_lidar_wall_s: " << t.lidar_s << "\n"
        << "stage_publish_wall_s: " << publish_wall_s << "\n"
        << "stage_wait_for_flight_wall_s: " << wait_wall_s << "\n"
        << "wait_for_start_wall_s: " << start_wait_wall_s << "\n"
        << "hold_after_release_wall_s: " << hold_wall_s << "\n"
        << "steps_offered_again: " << reoffers << "\n"
        << "rotor_command_gaps_reported: " << stale_gaps << "\n"
        << "stage_other_wall_s: " << wall_s - staged << "\n";
  }

  int run(const std::atomic<bool>& stop) {
    const auto wall0 = Clock::now();
    bool first = true;
    int rc = 0;
    spdlog::info("simulator running: {} mode, dt {:.4f} s, world '{}'",
                 config.lockstep ? "lockstep" : "real-time", sim->config().dt_s, sim->world().name());
    while (!stop.load()) {
      if (config.duration_s > 0 && sim->time_s() >= config.duration_s) break;
      const auto p0 = Clock::now();
      publishStep();
      const auto p1 = Clock::now();
      publish_wall_s += std::chrono::duration<double>(p1 - p0).count();
      if (config.lockstep) {
        rc = awaitCommand(stop, first);
        (first ? start_wait_wall_s : wait_wall_s) += std::chrono::duration<double>(Clock::now() - p1).count();
        if (rc != 0) break;
        first = false;
        if (released) {
          const auto h0 = Clock::now();
          holdUntilStopped(stop);
          hold_wall_s = std::chrono::duration<double>(Clock::now() - h0).count();
          break;
        }
      } else {
        bool commanded = false;
        while (command_r.take(command_msg)) {
          if (validCommand(command_msg)) {
            watchCommands(true);
            applyCommand(command_msg);
            commanded = true;
          } else {
            reject("non-finite, negative or absurd rotor speed");
          }
        }
        if (!commanded) watchCommands(false);
        const auto due = wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                     sim->time_s() / config.realtime_factor));
        std::this_thread::sleep_until(due);  // the process layer owns the pacing
      }
      sim->advance();
    }
    if (rc == 1) rc = 0;
    publishEvents();
    publishClock(false);
    // The peers learn that the run ended from this sample: deliver it (and the
    // last events) before the process goes.
    clock_w.waitForAcknowledgments(std::chrono::milliseconds(2000));
    event_w.waitForAcknowledgments(std::chrono::milliseconds(2000));
    const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
    writeMachine(wall);
    spdlog::info("simulator stopped at t = {:.2f} s after {:.1f} s wall ({:.1f}x real time), "
                 "{} collisions, {} rejected commands",
                 sim->time_s(), wall, wall > 0 ? sim->time_s() / wall : 0.0, sim->collisions(),
                 rejected_samples + sim->rejectedCommands());
    return rc;
  }
};

SimNode::SimNode(const SimNodeConfig& config, std::unique_ptr<Simulation> sim)
    : impl_(std::make_unique<Impl>(config, std::move(sim))) {}
SimNode::~SimNode() = default;
int SimNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }

}  // namespace mcq::sim
