#include "app/recorder.hpp"

#include <cstdio>

#include "mcq_commonPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"

#include "app/convert.hpp"
#include "app/dds_wait.hpp"
#include "app/record_sink.hpp"
#include "app/ground_client.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"

namespace mcq::ground::app {

Outcome runRecorder(const RecorderConfig& config, const std::atomic<bool>& stop) {
  RecordSink sink(config.out_dir);
  dds::Node node(defaultIssuer() + "-record", config.domain_id, dds::topology::Process::Ground);
  auto status = node.reader(dds::topics::kStatus);
  auto flight_events = node.reader(dds::topics::kFlightEvent);
  auto sim_events = node.reader(dds::topics::kSimEvent);
  auto battery = node.reader(dds::topics::kBattery);

  const bool has_deadline = config.timeout_s > 0.0;
  const auto deadline = has_deadline ? deadlineAfter(config.timeout_s) : Clock::time_point::max();
  auto last_status = Clock::now();
  bool any_status = false;
  bool link_lost = false;

  msg::MissionStatus st;
  msg::Event ev;
  msg::BatteryState bat;
  // Samples are reused: no allocation per sample once the strings have grown.
  while (!stop.load()) {
    while (status.take(st)) {
      sink.onStatus(fromMsg(st));
      last_status = Clock::now();
      if (link_lost) sink.note("info", "link_restored", "mission status received again");
      link_lost = false;
      any_status = true;
    }
    while (flight_events.take(ev)) sink.onEvent(fromMsg(ev));
    while (sim_events.take(ev)) sink.onEvent(fromMsg(ev));
    while (battery.take(bat)) sink.onBattery(fromMsg(bat));

    if (config.until_end && sink.missionEnded()) {
      const char* how = sink.endPhase() == mission::Phase::Aborted ? "aborted" : "landed";
      sink.note("info", "record_end", std::string("mission ended: ") + how);
      return {kExitOk, std::string("mission ended (") + how + "): " +
                           std::to_string(sink.statusRows()) + " status rows, " +
                           std::to_string(sink.eventRows()) + " event rows, " +
                           std::to_string(sink.invalidSamples()) + " invalid samples"};
    }
    const auto now = Clock::now();
    const double silent_s = std::chrono::duration<double>(now - last_status).count();
    if (any_status && !link_lost && silent_s > config.link_lost_after_s) {
      link_lost = true;
      sink.note("warning", "link_lost", "no mission status for more than " +
                                            std::to_string(static_cast<int>(config.link_lost_after_s)) + " s");
    }
    if (now >= deadline) {
      const std::string counts = std::to_string(sink.statusRows()) + " status rows, " +
                                 std::to_string(sink.eventRows()) + " event rows";
      if (config.until_end) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", config.timeout_s);
        return {kExitTimeout, std::string("mission did not end within ") + buf + " s (" + counts + ")"};
      }
      return {kExitOk, "recording stopped at the timeout: " + counts};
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
  if (config.until_end) return {kExitTimeout, "recording stopped before the mission ended (" + counts + ")"};
  return {kExitOk, "recording stopped: " + counts};
}

}  // namespace mcq::ground::app
