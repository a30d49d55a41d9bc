#pragma once
// A whole mission over real Fast DDS for integration tests: mcq_sim and
// mcq_flight as separate processes, this test as the ground station
// (plan upload, start command, status and event recording).
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mission/plan.hpp"

namespace mcq::testing {

struct MissionRunOptions {
  std::string world;                // path
  mission::MissionPlan plan;
  std::uint64_t seed = 1;
  double sim_duration_s = 600.0;    // simulated time limit
  std::chrono::seconds wall_limit{600};
  std::string run_dir;              // logs go here
  std::vector<std::string> flight_args;  // extra mcq_flight arguments
  std::vector<std::string> sim_args;     // extra mcq_sim arguments (e.g. --vehicle FILE, fault injection)
  bool realtime = false;            // mcq_sim --realtime instead of lockstep
};

struct StatusSample {
  double t_s = 0.0;
  int phase = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double explored_volume_m3 = 0.0;
  double battery_soc = 1.0;
  std::uint32_t repositions = 0;
  std::uint32_t frontiers_direct = 0, frontiers_indirect = 0;
  double distance_from_base_m = 0.0;
  std::uint32_t rejected_samples = 0;
  std::uint32_t refused_commands = 0;
};

struct MissionRunResult {
  bool plan_accepted = false;
  std::string plan_reason;
  bool start_accepted = false;
  std::string start_reason;
  std::vector<StatusSample> status;
  std::vector<std::string> phases;            // distinct phases in order, by name
  std::vector<std::string> sim_event_codes;   // e.g. "collision"
  std::vector<std::string> flight_event_codes;
  std::vector<std::string> flight_event_texts;
  bool landed = false;                        // status said LANDED after being airborne
  double wall_s = 0.0;
  int sim_exit = -99, flight_exit = -99;
  std::size_t collisions() const;
};

// on_tick, if given, is called about every 100 ms of wall time with the run's
// DDS domain and what has been recorded so far (a test can act on the run).
MissionRunResult runMission(const MissionRunOptions& options,
                            const std::function<void(int domain, const MissionRunResult&)>& on_tick = {});

int testDomain(int offset);

}  // namespace mcq::testing
