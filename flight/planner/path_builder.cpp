#include "planner/path_builder.hpp"

#include <algorithm>
#include <cmath>

namespace mcq::planner {

const char* toString(PlanResult r) {
  switch (r) {
    case PlanResult::kOk: return "ok";
    case PlanResult::kNoGoal: return "no goal";
    case PlanResult::kStartInvalid: return "start invalid";
    case PlanResult::kGoalInvalid: return "goal invalid";
    case PlanResult::kUnreachable: return "goal unreachable";
    case PlanResult::kExpansionCap: return "expansion cap reached";
  }
  return "?";
}

bool lineOfSight(CostMap& costs, const CellIndex& a, const CellIndex& b, double max_cost) {
  const Eigen::Vector3d pa = costs.centreOf(a), pb = costs.centreOf(b);
  const double len = (pb - pa).norm();
  // Quarter-cell sampling: a segment cannot clip a cell corner by more than
  // a quarter cell unseen, well inside the vehicle-radius clearance.
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.25 * costs.resolution()))));
  CellIndex last{a.x - 1, a.y, a.z};
  for (int i = 0; i <= n; ++i) {
    const CellIndex c = costs.cellOf(pa + (pb - pa) * (double(i) / n));
    if (c == last) continue;
    last = c;
    // The cost first (inline, one cache read): it rejects blocked cells
    // (kInf) and most unknown ones before the state is looked at.
    if (costs.cost(c) > max_cost) return false;
    if (costs.cachedState(c) != CellState::kFree) return false;
  }
  return true;
}

std::vector<CellIndex> shortcutCells(CostMap& costs, const std::vector<CellIndex>& cells) {
  std::vector<CellIndex> out;
  if (cells.empty()) return out;
  out.push_back(cells.front());
  std::size_t i = 0;
  while (i + 1 < cells.size()) {
    std::size_t j = i + 1;
    double worst = std::max(costs.cost(cells[i]), costs.cost(cells[j]));
    while (j + 1 < cells.size()) {
      const double w = std::max(worst, costs.cost(cells[j + 1]));
      if (!lineOfSight(costs, cells[i], cells[j + 1], w)) break;
      worst = w;
      ++j;
    }
    out.push_back(cells[j]);
    i = j;
  }
  return out;
}

void buildWaypoints(CostMap& costs, const std::vector<CellIndex>& cells,
                    const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                    bool start_snapped, bool goal_snapped, bool simplify, Path& out) {
  out.waypoints_W.clear();
  const std::vector<CellIndex> kept = simplify ? shortcutCells(costs, cells) : cells;
  out.waypoints_W.push_back(start_W);
  // A snapped start lies in an untraversable or unknown cell: lead the
  // controller back to the free cell first.
  if (start_snapped && !kept.empty()) out.waypoints_W.push_back(costs.centreOf(kept.front()));
  for (std::size_t i = 1; i < kept.size(); ++i) out.waypoints_W.push_back(costs.centreOf(kept[i]));
  if (!goal_snapped && kept.size() > 1) out.waypoints_W.back() = goal_W;
  if (kept.size() == 1 && !goal_snapped) out.waypoints_W.push_back(goal_W);
}

}  // namespace mcq::planner
