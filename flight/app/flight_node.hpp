#pragma once
// The flight process's DDS layer around onboard::Onboard: takes the
// simulator's (or the vehicle's) clock, IMU samples, navigation fixes, scans
// and battery, and the ground's plans, commands and map requests; checks
// each sample and converts it; answers the lockstep steps; publishes rotor
// commands, status, events and map chunks. What is flown, when exploration
// results take effect and what is recorded is decided onboard.

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "app/clock.hpp"
#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/flight_stack.hpp"
#include "onboard/downlink_store.hpp"
#include "onboard/onboard.hpp"

namespace mcq::flight {

struct FlightNodeConfig {
  int domain_id = 0;
  // Lockstep: do not answer the first step until the mission is started, so
  // the mission begins at simulated t = 0 in every run (determinism).
  bool hold_until_start = true;
  // Lockstep: how long (wall time) the step where the ground link would be
  // declared lost waits for a late heartbeat first (docs/ground-link.md).
  double link_wait_wall_s = 2.0;
  // Test bench: cuts of the ground link on simulated time, [at_s, at_s + for_s):
  // statuses and events stamped inside are stored, not sent; the ground's
  // store requests are not answered (docs/ground-link.md).
  struct Outage {
    double at_s = 0.0, for_s = 0.0;
  };
  std::vector<Outage> link_outages;
  // Estimate source, exploration latency, status rate, recorder (log dir,
  // map.bt, map snapshots): onboard/onboard.hpp.
  onboard::OnboardConfig onboard;
  // A restarted flight (mcq_flight --recover, docs/restart.md): the
  // checkpoint it goes on from. Its logs are appended to (set
  // onboard.recorder.resume too), its store reads its earlier rows back
  // and its sequence numbers go on after the checkpoint's.
  std::optional<onboard::LoadedCheckpoint> recover;
};

class FlightNode {
 public:
  // `clock` is the process's one time source (shared with the NMPC's compute
  // cap, which main wires to it).
  FlightNode(const FlightNodeConfig& config, std::shared_ptr<Clock> clock,
             const autonomy::FlightStackConfig& stack,
             const autonomy::ExplorationPipelineConfig& pipeline);
  ~FlightNode();
  int run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcq::flight
