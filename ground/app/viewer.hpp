#pragma once
// `mcq_ground view`: the live view of a mission for Foxglove (docs/foxglove.md).
// Reads the vehicle state, the scans, the mission status and the flight's view
// topics (frontier sets, D*+ path, coarse map) over DDS, turns them into
// Foxglove's well-known JSON schemas (ground/foxglove/scene.hpp) and serves
// them on a Foxglove WebSocket server (foxglove_server.hpp).
#include <atomic>
#include <cstdio>
#include <string>

#include "app/outcome.hpp"

namespace mcq::ground::app {

struct ViewConfig {
  int domain_id = 0;
  std::string host = "127.0.0.1";
  int port = 8765;              // 0: any free port (printed)
  double timeout_s = 0.0;       // > 0: stop after this many seconds
  bool until_end = false;       // stop (exit 0) a few seconds after the mission has ended
  double pose_hz = 30.0;        // at most this many poses and transforms a wall second
  double scan_hz = 5.0;         // at most this many scans a wall second (each ~350 KB of JSON)
  double trajectory_hz = 2.0;   // trajectory messages a wall second
  double trajectory_step_m = 0.5;  // a trajectory pose every this far flown
  // The simulator's state writer or the flight's status writer not matched
  // this long (wall time): the view joins the domain again
  // (dds::Node::rejoin). 0: never.
  double rejoin_after_s = 20.0;
};

// The channels: ground/foxglove/view_channels.hpp.

// Runs until `stop` (or the timeout / the mission's end). Prints the URL
// to `out` once listening. Exit codes: 0; 2 for a host that is not an IP
// address; 3 when it cannot listen.
Outcome runView(const ViewConfig& config, const std::atomic<bool>& stop, std::FILE* out);

}  // namespace mcq::ground::app
