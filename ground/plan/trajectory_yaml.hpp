#pragma once
// Internal to ground/plan: the `trajectory:` list of a plan file (docs/
// ground-station.md "Trajectory plans"): pieces flown one after the other --
// explicit points, a CSV file of points, and generated test manoeuvres
// (hover, step, figure-eight) -- expanded here into mission::TrajectoryPoint.
#include <string>
#include <vector>

#include "mission/plan.hpp"
#include "plan/yaml_fields.hpp"

namespace mcq::ground::detail {

// Where an expanded point came from, so that mission::validatePlan's issue
// on "trajectory[k]..." is reported against the plan file's field and line.
struct PointOrigin {
  std::string field;  // "trajectory[1].points[3]" (one point) or "trajectory[2].figure_eight" (a piece)
  int line = -1;      // line in the plan file
  std::string where;  // for pieces: "expanded point 17" or "legs.csv line 12"
  bool single = false;  // field names this very point (explicit points)
};

// Reads the trajectory node (a list of pieces) into plan.trajectory; relative
// CSV paths are taken from base_dir. Issues go into the report; origins gets
// one entry per expanded point. max_speed_m_s is the plan's, for the
// generated shapes' own speed check.
void readTrajectory(const YAML::Node& node, int line, const std::string& base_dir, double max_speed_m_s,
                    mission::MissionPlan& plan, std::vector<PointOrigin>& origins, Report& report);

// Rewrites validatePlan's "trajectory[k]..." issues to the plan file's field
// and line (one issue per piece, with a count of the others).
std::vector<Issue> mapTrajectoryIssues(const std::vector<Issue>& issues, const std::vector<PointOrigin>& origins,
                                       int trajectory_line);

}  // namespace mcq::ground::detail
