#pragma once
// The simulator process's DDS layer: publishes the step's state, scan,
// battery, events and clock; in lockstep waits for the flight stack's command
// for that step before advancing; in real time paces to the wall clock.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/simulation.hpp"

namespace mcq::sim {

struct SimNodeConfig {
  int domain_id = 0;
  bool lockstep = true;
  double duration_s = 0.0;            // simulated time limit, 0 = until stopped
  double first_command_timeout_s = 0; // wall s to wait for the flight stack, 0 = forever
  double stall_timeout_s = 60.0;      // wall s without the awaited command -> stop with error
  double realtime_factor = 1.0;       // real-time mode: simulated s per wall s
  // Real time: no rotor command for this much simulated time (a flight
  // computer that stopped or restarts) is reported (sim event
  // rotor_commands_stale, then rotor_commands_resumed); the rotors hold the
  // last command meanwhile, as ESCs do. 0: not reported.
  double command_stale_s = 0.25;
  // Lockstep: no flight stack matched on the command topic this long (wall s)
  // while a step waits: the simulator joins the DDS domain again
  // (dds::Node::rejoin) and offers the step anew. 0: never.
  double rejoin_after_s = 10.0;
  std::string record_dir;             // if set: sim_truth.csv (ground truth at 10 Hz)
};

class SimNode {
 public:
  SimNode(const SimNodeConfig& config, std::unique_ptr<Simulation> sim);
  ~SimNode();
  // Runs until the duration is reached or stop is set. Returns the process
  // exit code (0 ok, 3 the flight stack stalled in lockstep).
  int run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcq::sim
