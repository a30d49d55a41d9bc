#include "app/recorder.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "mcq_commonPubSubTypes.h"
#include "mcq_lidarPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"
#include "mcq_vehiclePubSubTypes.h"
#include "mcq_viewPubSubTypes.h"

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

// The mission log's path: mission.mcap, or for a restarted recorder whose
// run already has one, mission-2.mcap, mission-3.mcap, ... (never overwritten).
std::string mcapPath(const RecorderConfig& config) {
  const std::filesystem::path dir(config.out_dir);
  std::filesystem::path p = dir / kMissionMcap;
  if (!config.append) return p.string();
  const std::string stem = p.stem().string(), ext = p.extension().string();
  for (int n = 2; std::filesystem::exists(p); ++n) p = dir / (stem + "-" + std::to_string(n) + ext);
  return p.string();
}

std::string gapText(const SeqGap& g) {
  return g.first == g.last ? std::to_string(g.first) : std::to_string(g.first) + "-" + std::to_string(g.last);
}

void allowForLinkDelay(RecorderConfig& config, double link_delay_s) {
  if (!(link_delay_s > 0.0)) return;
  constexpr double kRepair_s = 3.0;  // Fast DDS's default heartbeat period of a reliable writer
  config.downlink.retry_s += 2.0 * link_delay_s;
  config.downlink.give_up_s += 6.0 * link_delay_s;
  config.link_lost_after_s += kRepair_s + 2.0 * link_delay_s;
  // A new participant's discovery and secure handshakes take many round
  // trips over the link (about 48 s at 5 s one way): joining again sooner
  // would start them over for ever.
  if (config.rejoin_after_s > 0.0) config.rejoin_after_s += kRejoinPerDelay * link_delay_s;
}

Outcome runRecorder(const RecorderConfig& config, const std::atomic<bool>& stop) {
  RecordSink sink(config.out_dir, config.append);
  std::optional<MissionLog> log;
  if (config.mcap) {
    const std::string path = mcapPath(config);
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
  // The ground link: heartbeats to the flight, store and forward from it.
  auto heartbeat_w = node.writer(dds::topics::kGroundHeartbeat);
  auto downlink_req_w = node.writer(dds::topics::kDownlinkRequest);
  auto downlink_r = node.reader(dds::topics::kDownlinkReply);
  const std::string issuer = defaultIssuer() + "-record";
  std::uint16_t ch_status = 0, ch_flight_events = 0, ch_sim_events = 0, ch_battery = 0;
  std::uint16_t ch_heartbeat = 0, ch_downlink_req = 0, ch_downlink_reply = 0;
  if (log) {
    // The ground link's own traffic too: what it sent and what came back.
    ch_heartbeat = log->channel(dds::topics::kGroundHeartbeat);
    ch_downlink_req = log->channel(dds::topics::kDownlinkRequest);
    ch_downlink_reply = log->channel(dds::topics::kDownlinkReply);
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
  std::optional<Logged<msg::FrontierSets>> view_frontiers;
  std::optional<Logged<msg::PlannedPath>> view_path;
  std::optional<Logged<msg::MapCells>> view_map;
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
    // The flight's copies for the live view (frontier sets, D*+ path, coarse map).
    view_frontiers.emplace(logged(node, log, dds::topics::kViewFrontiers));
    view_path.emplace(logged(node, log, dds::topics::kViewPath));
    view_map.emplace(logged(node, log, dds::topics::kViewMap));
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
    view_frontiers->drain(log);
    view_path->drain(log);
    view_map->drain(log);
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
  msg::DownlinkReply reply;
  // Store and forward: the flight's statuses and events by seq (seq 0: the
  // lockstep hold's announcements before the start, not numbered, taken as
  // they come).
  Resequencer<StatusSample> status_seq(config.downlink);
  Resequencer<EventSample> event_seq(config.downlink);
  std::uint32_t request_id = 0;
  auto wallNow = [] { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); };
  // In lockstep a filled gap is the machine's (a recorder that fell behind, a
  // restart): logged, not recorded; a gap given up is a loss of the record.
  auto logDownlink = [&](const std::string& text) { std::fprintf(stderr, "record: %s\n", text.c_str()); };
  auto ask = [&](msg::DownlinkStream stream, const SeqGap& g) {
    msg::DownlinkRequest r;
    r.stamp(dds::stampNs(0));
    r.request_id(++request_id);
    r.issuer(issuer);
    r.stream(stream);
    r.first_seq(g.first);
    r.last_seq(g.last);
    downlink_req_w.write(r);
    logWrite(ch_downlink_req, r);
    logDownlink(std::string("asking the flight's store for ") +
                (stream == msg::DOWNLINK_STATUS ? "status" : "event") + " seq " + gapText(g));
  };
  auto lost = [&](const char* code, const char* what, const SeqGap& g, const char* why) {
    sink.note("warning", code, std::string("flight ") + what + " seq " + gapText(g) + " not recorded: " + why);
  };
  auto drainSeq = [&] {
    status_seq.drain([&](const StatusSample& s) { sink.onStatus(s); });
    event_seq.drain([&](const EventSample& e) { sink.onEvent(e); });
  };
  // Heartbeats: on every new status, and at least every heartbeat_period_s.
  long long echo_t_ns = 0;
  std::uint32_t echo_seq = 0, heartbeat_seq = 0;
  double last_heartbeat_s = -1e300;
  auto heartbeat = [&](bool news) {
    const double now = wallNow();
    if (!news && now - last_heartbeat_s < config.heartbeat_period_s) return;
    msg::GroundHeartbeat h;
    h.seq(++heartbeat_seq);
    h.issuer(issuer);
    h.echo_t_ns(echo_t_ns);
    h.echo_status_seq(echo_seq);
    heartbeat_w.write(h);
    logWrite(ch_heartbeat, h);
    last_heartbeat_s = now;
  };
  // A flight stack that is there but never matches (dds/node.hpp, rejoin):
  // a new participant of ours matches it afresh.
  std::optional<Clock::time_point> ended_at;  // when the mission's end was first seen
  dds::RejoinWatch rejoin_watch(std::chrono::milliseconds(static_cast<long long>(config.rejoin_after_s * 1000.0)));
  // Samples are reused: no allocation per sample once the strings have grown.
  while (!stop.load()) {
    if (config.rejoin_after_s > 0.0 && rejoin_watch.due(status.matched() > 0)) {
      node.rejoin();
      sink.note("warning", "dds_rejoin",
                "no flight stack's status writer matched for " + std::to_string(static_cast<int>(config.rejoin_after_s)) +
                    " s: the recorder joined the DDS domain again (" + std::to_string(node.rejoins()) + " so far)");
    }
    drainLogged();
    bool news = false;
    while (status.take(st)) {
      if (st.stamp().t_ns() > echo_t_ns) {
        echo_t_ns = st.stamp().t_ns();
        echo_seq = st.seq();
        news = true;
      }
      if (st.seq() == 0) sink.onStatus(fromMsg(st));
      else status_seq.add(st.seq(), fromMsg(st));
      logWrite(ch_status, st);
      last_status = Clock::now();
      if (link_lost) noteLink("info", "link_restored", "mission status received again");
      link_lost = false;
      any_status = true;
    }
    heartbeat(news);
    while (flight_events.take(ev)) {
      if (ev.seq() == 0) sink.onEvent(fromMsg(ev));
      else event_seq.add(ev.seq(), fromMsg(ev));
      logWrite(ch_flight_events, ev);
    }
    while (downlink_r.take(reply)) {
      logWrite(ch_downlink_reply, reply);
      if (reply.issuer() != issuer) continue;  // another recorder's answer
      const bool is_status = reply.stream() == msg::DOWNLINK_STATUS;
      std::size_t fresh = 0;
      if (is_status)
        for (const auto& m : reply.statuses()) fresh += status_seq.add(m.seq(), fromMsg(m)) ? 1 : 0;
      else
        for (const auto& m : reply.events()) fresh += event_seq.add(m.seq(), fromMsg(m)) ? 1 : 0;
      if (fresh > 0) logDownlink("the flight's store sent " + std::to_string(fresh) + (is_status ? " statuses" : " events"));
      // What the flight no longer holds (0: it holds nothing).
      const std::uint32_t first_stored = reply.first_stored_seq() == 0 ? UINT32_MAX : reply.first_stored_seq();
      if (auto g = is_status ? status_seq.storedFrom(first_stored) : event_seq.storedFrom(first_stored))
        lost(is_status ? "telemetry_gap" : "event_gap", is_status ? "status" : "event", *g,
             "no longer in the flight's store");
    }
    drainSeq();
    {
      const double now = wallNow();
      if (auto g = status_seq.toRequest(now)) ask(msg::DOWNLINK_STATUS, *g);
      if (auto g = event_seq.toRequest(now)) ask(msg::DOWNLINK_EVENTS, *g);
      if (auto g = status_seq.giveUp(now)) lost("telemetry_gap", "status", *g, "the flight's store did not answer");
      if (auto g = event_seq.giveUp(now)) lost("event_gap", "event", *g, "the flight's store did not answer");
      drainSeq();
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

    // The end: the mission's last status, and the flight's mission_end event
    // that follows it (a few seconds at most: it may be on its way still).
    if (config.until_end && sink.missionEnded() && !ended_at) ended_at = Clock::now();
    if (config.until_end && sink.missionEnded() && !event_seq.waiting() &&
        (sink.missionEndEventSeen() || Clock::now() - *ended_at > std::chrono::seconds(5))) {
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
