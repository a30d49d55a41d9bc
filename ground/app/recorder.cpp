#include "app/recorder.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"

#include "app/convert.hpp"
#include "app/dds_wait.hpp"
#include "app/mission_log.hpp"
#include "app/record_sink.hpp"
#include "app/ground_client.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"

namespace mcq::ground::app {

namespace {

// A topic the recorder takes only for the mission log.
template <typename T>
struct Logged {
  dds::Reader<T> reader;
  std::uint16_t channel = 0;
  T sample{};
  void drain(std::optional<MissionLog>& log) {
    while (reader.take(sample))
      if (log) log->write(channel, sample);
  }
};

template <typename T>
Logged<T> logged(dds::Node& node, std::optional<MissionLog>& log, const dds::Topic<T>& topic) {
  Logged<T> l{node.reader(topic)};
  if (log) l.channel = log->channel(topic);
  return l;
}

}  // namespace

Outcome runRecorder(const RecorderConfig& config, const std::atomic<bool>& stop) {
  RecordSink sink(config.out_dir);
  std::optional<MissionLog> log;
  if (config.mcap) {
    const std::string path = (std::filesystem::path(config.out_dir) / kMissionMcap).string();
    try {
      log.emplace(path);
    } catch (const mcap::McapError& e) {
      sink.note("error", "mcap_failed", std::string("no mission log: ") + e.what());
    }
  }
  auto noteLogError = [&] {
    if (!log) return;
    if (auto e = log->takeNewError()) sink.note("error", "mcap_failed", "mission log stopped: " + *e);
  };
  dds::Node node(defaultIssuer() + "-record", config.domain_id, dds::topology::Process::Ground);
  auto status = node.reader(dds::topics::kStatus);
  auto flight_events = node.reader(dds::topics::kFlightEvent);
  auto sim_events = node.reader(dds::topics::kSimEvent);
  auto battery = node.reader(dds::topics::kBattery);
  std::uint16_t ch_status = 0, ch_flight_events = 0, ch_sim_events = 0, ch_battery = 0;
  if (log) {
    ch_status = log->channel(dds::topics::kStatus);
    ch_flight_events = log->channel(dds::topics::kFlightEvent);
    ch_sim_events = log->channel(dds::topics::kSimEvent);
    ch_battery = log->channel(dds::topics::kBattery);
  }
  auto logWrite = [&](std::uint16_t ch, auto& sample) {
    if (log) log->write(ch, sample);
  };
  // The topics of the mission log alone (dds/topology.hpp: mcq_ground record).
  // Without the log they are not subscribed: the recorder stays what it was.
  std::optional<Logged<msg::SimClock>> clock;
  std::optional<Logged<msg::VehicleState>> state;
  std::optional<Logged<msg::ImuSample>> imu;
  std::optional<Logged<msg::LidarScan>> scans;
  std::optional<Logged<msg::ActuatorCommand>> actuators;
  std::optional<Logged<msg::MissionPlan>> plan;
  std::optional<Logged<msg::PlanAck>> plan_ack;
  std::optional<Logged<msg::MissionCommand>> command;
  std::optional<Logged<msg::CommandAck>> command_ack;
  std::optional<Logged<msg::MapRequest>> map_request;
  std::optional<Logged<msg::MapChunk>> map_chunk;
  if (log) {
    clock.emplace(logged(node, log, dds::topics::kClock));
    state.emplace(logged(node, log, dds::topics::kVehicleState));
    imu.emplace(logged(node, log, dds::topics::kImu));
    // Best effort when the simulator paces to the wall clock, reliable in lockstep.
    scans.emplace(logged(node, log, config.realtime ? dds::topics::kLidar : dds::topics::kLidarLockstep));
    actuators.emplace(logged(node, log, dds::topics::kActuators));
    plan.emplace(logged(node, log, dds::topics::kPlan));
    plan_ack.emplace(logged(node, log, dds::topics::kPlanAck));
    command.emplace(logged(node, log, dds::topics::kCommand));
    command_ack.emplace(logged(node, log, dds::topics::kCommandAck));
    map_request.emplace(logged(node, log, dds::topics::kMapRequest));
    map_chunk.emplace(logged(node, log, dds::topics::kMapChunk));
    noteLogError();
  }
  auto drainLogged = [&] {
    if (!log) return;
    clock->drain(log);
    state->drain(log);
    imu->drain(log);
    scans->drain(log);
    actuators->drain(log);
    plan->drain(log);
    plan_ack->drain(log);
    command->drain(log);
    command_ack->drain(log);
    map_request->drain(log);
    map_chunk->drain(log);
  };
  // The summary of the log is written on every way out (a signal too).
  auto finishLog = [&](Outcome out) {
    if (!log) return out;
    drainLogged();
    const bool ok = log->finish();
    noteLogError();
    if (ok) {
      out.message += "; " + std::to_string(log->messages()) + " messages in " + kMissionMcap;
    } else {
      out.message += "; mission log incomplete: " + log->error();
      // The CSV files are complete: a failed log alone does not fail the run.
    }
    return out;
  };

  const bool has_deadline = config.timeout_s > 0.0;
  const auto deadline = has_deadline ? deadlineAfter(config.timeout_s) : Clock::time_point::max();
  auto last_status = Clock::now();
  bool any_status = false;
  bool link_lost = false;
  // The link watch runs on the wall clock. In lockstep a silence is the
  // machine being slow, not the link: it goes to the log (logs/ground.log),
  // not into events.csv, which stays the same for a seed.
  auto noteLink = [&](const char* severity, const char* code, const std::string& text) {
    if (config.realtime) sink.note(severity, code, text);
    else std::fprintf(stderr, "record: %s: %s (lockstep: the machine, not the link)\n", code, text.c_str());
  };

  msg::MissionStatus st;
  msg::Event ev;
  msg::BatteryState bat;
  // Samples are reused: no allocation per sample once the strings have grown.
  while (!stop.load()) {
    drainLogged();
    while (status.take(st)) {
      sink.onStatus(fromMsg(st));
      logWrite(ch_status, st);
      last_status = Clock::now();
      if (link_lost) noteLink("info", "link_restored", "mission status received again");
      link_lost = false;
      any_status = true;
    }
    while (flight_events.take(ev)) {
      sink.onEvent(fromMsg(ev));
      logWrite(ch_flight_events, ev);
    }
    while (sim_events.take(ev)) {
      sink.onEvent(fromMsg(ev));
      logWrite(ch_sim_events, ev);
    }
    while (battery.take(bat)) {
      sink.onBattery(fromMsg(bat));
      logWrite(ch_battery, bat);
    }
    noteLogError();

    if (config.until_end && sink.missionEnded()) {
      const char* how = sink.endPhase() == mission::Phase::Aborted ? "aborted" : "landed";
      sink.note("info", "record_end", std::string("mission ended: ") + how);
      return finishLog({kExitOk, std::string("mission ended (") + how + "): " +
                                     std::to_string(sink.statusRows()) + " status rows, " +
                                     std::to_string(sink.eventRows()) + " event rows, " +
                                     std::to_string(sink.invalidSamples()) + " invalid samples"});
    }
    const auto now = Clock::now();
    const double silent_s = std::chrono::duration<double>(now - last_status).count();
    if (any_status && !link_lost && silent_s > config.link_lost_after_s) {
      link_lost = true;
      noteLink("warning", "link_lost", "no mission status for more than " +
                                           std::to_string(static_cast<int>(config.link_lost_after_s)) + " s");
    }
    if (now >= deadline) {
      const std::string counts = std::to_string(sink.statusRows()) + " status rows, " +
                                 std::to_string(sink.eventRows()) + " event rows";
      if (config.until_end) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", config.timeout_s);
        return finishLog({kExitTimeout, std::string("mission did not end within ") + buf + " s (" + counts + ")"});
      }
      return finishLog({kExitOk, "recording stopped at the timeout: " + counts});
    }
    node.wait(std::chrono::milliseconds(200));
  }
  // How many writers were matched tells a silent peer from a deaf recorder.
  const std::string counts = std::to_string(sink.statusRows()) + " status rows, " +
                             std::to_string(sink.eventRows()) + " event rows; writers matched: status " +
                             std::to_string(status.matched()) + ", flight events " +
                             std::to_string(flight_events.matched()) + ", sim events " +
                             std::to_string(sim_events.matched()) + ", battery " + std::to_string(battery.matched());
  sink.note("info", "record_end", "recording stopped by a signal");
  // With --until-end a stop before the end is not a clean end.
  if (config.until_end)
    return finishLog({kExitTimeout, "recording stopped before the mission ended (" + counts + ")"});
  return finishLog({kExitOk, "recording stopped: " + counts});
}

}  // namespace mcq::ground::app
