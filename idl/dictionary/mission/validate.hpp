#pragma once
// Range checks of a mission plan, run by the ground before upload and by the
// flight stack again on reception (never trust the link).
#include <string>
#include <vector>

#include "mission/plan.hpp"

namespace mcq::mission {

struct PlanIssue {
  std::string field;    // dotted path as in the plan file, e.g. "exploration.n_neighbours"
  std::string message;  // what is wrong, with the offending value
  int line = -1;        // 1-based line in the plan file, -1 if unknown
};

// Limits (documented in docs/mission.md).
constexpr double kMaxTimeBudget_s = 3600.0;
constexpr double kMaxSpeed_m_s = 3.0;
constexpr double kMaxCoordinate_m = 1e4;   // home and geofence corners, |x|, |y|, |z| (a lava tube is km long at most)
constexpr double kMaxReserveFrac = 0.9;
constexpr double kMaxTakeoffHeight_m = 50.0;
constexpr double kMaxStopPlanning_s = 60.0;  // stop-and-plan baseline: planning time, s
constexpr std::size_t kMaxTrajectoryPoints = 20000;  // 1000 s at 20 Hz
constexpr double kMaxTrajectoryOffset_m = 1000.0;
// A timed heading change no faster than the flight stack's yaw reference turns
// (control::YawReferenceConfig::max_rate_rad_s): faster, the heading lags the plan.
constexpr double kMaxTrajectoryYawRate_rad_s = 0.5;

// Empty result = valid plan.
std::vector<PlanIssue> validatePlan(const MissionPlan& plan);

// "field: message; field: message" -- for acks and logs.
std::string formatIssues(const std::vector<PlanIssue>& issues);

}  // namespace mcq::mission
