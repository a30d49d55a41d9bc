#pragma once
// `mcq_ground replay RUN/mission.mcap`: a recorded mission published again
// over DDS, paced by its mission clock, so that the live view, `mcq_ground
// watch` or `mcq_ground record` (and from its files `report` and `compare`)
// see it as they saw the mission. Each topic is published by the role the
// topology gives it (dds/topology.hpp), one participant per role, so that
// under DDS-Security the key folder's simulator, flight and ground
// identities write exactly what they may. Replay onto a domain of its own:
// its plan and commands are the recorded ones. docs/mcap.md.
#include <atomic>
#include <string>
#include <vector>

#include "app/outcome.hpp"

namespace mcq::ground::app {

struct ReplayConfig {
  std::string mcap_path;
  int domain_id = 0;
  double rate = 1.0;                  // mission seconds per wall second
  std::vector<std::string> wait_for;  // topics whose writer waits for a matched reader before the first sample
  double match_timeout_s = 30.0;      // how long wait_for waits
};

// Whether replay can publish the topic (every topic of the topology).
bool replayable(const std::string& topic);

// Publishes every message; exit 0 when done (every reliable sample
// acknowledged or 10 s passed), 2 for a file that cannot be read or names a
// topic replay does not know, 3 when a reader never matched.
Outcome runReplay(const ReplayConfig& config, const std::atomic<bool>& stop);

}  // namespace mcq::ground::app
