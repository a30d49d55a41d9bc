#pragma once
// Planner outputs shared by D*+ and the A* baseline.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace mcq::planner {

struct Path {
  std::vector<Eigen::Vector3d> waypoints_W;  // start_W first, goal last
  double cost = 0.0;                         // grid cost of the cell path (D*+ cost units * m)
};

enum class PlanResult {
  kOk,
  kNoGoal,          // replan() before plan()
  kStartInvalid,    // no traversable free cell within snap radius of the start
  kGoalInvalid,     // same for the goal, or the goal cell became untraversable
  kUnreachable,     // search exhausted: no path inside the search bound
  kExpansionCap,    // work bound hit; D*+ can continue on the next replan()
};
const char* toString(PlanResult r);

struct PlanStats {
  PlanResult result = PlanResult::kOk;
  std::string reason;              // human-readable, for logs / the explorer
  std::size_t expanded = 0;        // nodes expanded in the last call
  std::size_t vertex_updates = 0;  // D*+: vertices re-evaluated by the last updateCells()
  std::size_t cells_changed = 0;   // D*+: cells whose cost changed in the last updateCells()
  std::size_t path_cells = 0;      // cells on the raw grid path
  bool start_snapped = false;
  bool goal_snapped = false;
  bool full_search = false;        // D*+: the last call searched from scratch
  bool change_near_goal = false;   // D*+: last updateCells() chose a fresh search
  std::size_t forward_expanded = 0;  // D*+: of `expanded`, by the forward search from the start
  bool forward_answered = false;     // D*+: the forward search gave the path (no backward loop)
};

}  // namespace mcq::planner
