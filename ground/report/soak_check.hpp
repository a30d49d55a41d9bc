#pragma once
// The soak's check of one run folder (mcq_campaign --soak, ./mcq soak;
// docs/campaigns.md "Soak"): the run passed, no process of it failed or
// crashed, and no telemetry row was lost on the way to the ground: every
// status the flight kept on board (flight/status_log.csv) up to the last one
// the recorder wrote is in the run's telemetry.csv.
#include <string>
#include <vector>

namespace mcq::ground {

// What is wrong with the run in `run_dir`, one line each; empty: nothing.
std::vector<std::string> soakProblems(const std::string& run_dir);

}  // namespace mcq::ground
