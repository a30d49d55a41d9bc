#pragma once
// `mcq_ground record`: subscribes MissionStatus, both Event topics and
// BatteryState and hands every sample to a RecordSink as it arrives; the
// flight's statuses and events in seq order, the ones it missed asked again
// from the flight's store (docs/ground-link.md), while a GroundHeartbeat
// tells the flight that the ground hears it; with
// the mission log on (the default) it also subscribes every other topic of
// the mission and writes every sample of all of them to RUN/mission.mcap
// (app/mission_log.hpp, docs/mcap.md).
#include <atomic>
#include <string>

#include "app/outcome.hpp"
#include "app/resequencer.hpp"

namespace mcq::ground::app {

struct RecorderConfig {
  int domain_id = 0;
  std::string out_dir;
  bool until_end = false;     // stop (exit 0) when the mission ended
  double timeout_s = 0.0;     // > 0: stop after this wall time (exit 3 with until_end)
  double link_lost_after_s = 3.0;  // no status this long -> a "link_lost" event row
  bool mcap = true;           // write mission.mcap (--no-mcap: off)
  bool realtime = false;      // the simulator paces to the wall clock: best-effort scan reader
  // A restarted recorder: append to the run directory's files, never
  // truncate, and write only what they do not hold yet (RecordSink).
  bool append = false;
  double heartbeat_period_s = 1.0;  // a GroundHeartbeat at least this often (and on every new status)
  ResequencerConfig downlink;       // store and forward: ask again, give up
  // No flight stack's status writer matched this long (wall time): the
  // recorder joins the domain again (dds::Node::rejoin), then fills what it
  // missed from the flight's store. 0: never.
  double rejoin_after_s = 20.0;
};

// The recorder's waits over a link with this one-way delay (s of wall time;
// `mcq_ground --link-delay`, docs/ground-link.md). A sample lost on the link
// comes late by a repair of the reliable protocol: the writer's next
// heartbeat (Fast DDS's default period, 3 s), the reader's negative ack and the
// repair, so up to 3 s + 2 x delay, and everything after it in that stream
// waits for it. The store is asked again after a round trip (retry_s + 2 x
// delay), a gap is given up after three round trips more (give_up_s + 6 x
// delay), and the wall-clock link watch allows for one repair (+ 3 s + 2 x delay).
void allowForLinkDelay(RecorderConfig& config, double link_delay_s);
// Seconds added to a --rejoin-after wait per second of one-way link delay
// (the recorder's and the live view's).
inline constexpr double kRejoinPerDelay = 24.0;

// Runs until `stop` is set (exit 0), the mission ends (until_end, exit 0) or
// the timeout passes. Throws CsvError / DdsError on set-up failures.
Outcome runRecorder(const RecorderConfig& config, const std::atomic<bool>& stop);

}  // namespace mcq::ground::app
