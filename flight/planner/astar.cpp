#include "planner/astar.hpp"

#include <algorithm>
#include <queue>
#include <vector>

#include <octomap/OcTree.h>

#include "planner/path_builder.hpp"

namespace mcq::planner {
namespace {
struct Node {
  double g = CostMap::kInf;
  std::uint64_t parent = map_core::kNoKey;
  bool closed = false;
};
struct Entry {
  double f;
  double g;
  std::uint64_t key;
  bool operator>(const Entry& o) const { return f > o.f || (f == o.f && g < o.g); }
};
}  // namespace

AStarPlanner::AStarPlanner(const Config& config) : config_(config), costs_(config.cost) {}

bool AStarPlanner::plan(const octomap::OcTree& map, const Eigen::Vector3d& start_W,
                        const Eigen::Vector3d& goal_W, Path& out) {
  costs_.build(map);
  return plan(costs_, start_W, goal_W, out);
}

bool AStarPlanner::plan(CostMap& costs, const Eigen::Vector3d& start_W,
                        const Eigen::Vector3d& goal_W, Path& out) {
  stats_ = PlanStats{};
  out = Path{};
  CellIndex start, goal;
  if (!costs.validPoint(start_W)) {
    stats_.result = PlanResult::kStartInvalid;
    stats_.reason = "start_W is not finite or outside the map extent";
    return false;
  }
  if (!costs.validPoint(goal_W)) {
    stats_.result = PlanResult::kGoalInvalid;
    stats_.reason = "goal_W is not finite or outside the map extent";
    return false;
  }
  if (!costs.snap(costs.cellOf(start_W), config_.snap_radius_m, start)) {
    stats_.result = PlanResult::kStartInvalid;
    stats_.reason = "no free traversable cell within snap radius of the start";
    return false;
  }
  if (!costs.snap(costs.cellOf(goal_W), config_.snap_radius_m, goal)) {
    stats_.result = PlanResult::kGoalInvalid;
    stats_.reason = "no free traversable cell within snap radius of the goal";
    return false;
  }
  stats_.start_snapped = start != costs.cellOf(start_W);
  stats_.goal_snapped = goal != costs.cellOf(goal_W);
  stats_.full_search = true;

  // Admissible and consistent: every cell costs >= 1, so a path costs at
  // least its 26-grid length (the same heuristic as D*+).
  const double res = costs.resolution();
  auto h = [&](const CellIndex& c) { return gridDistance(c, goal) * res * (1.0 - 1e-9); };

  map_core::HashMap<Node> nodes(1 << 14);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const std::uint64_t start_key = packCell(start), goal_key = packCell(goal);
  nodes.insert(start_key, Node{}).first->g = 0.0;
  open.push({h(start), 0.0, start_key});
  bool found = false;
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    Node* n = nodes.find(e.key);
    if (n->closed || e.g > n->g) continue;  // lazy deletion
    n->closed = true;
    if (e.key == goal_key) {
      found = true;
      break;
    }
    if (++stats_.expanded > config_.max_expansions) break;
    const CellIndex u = unpackCell(e.key);
    const double cu = costs.cost(u);
    const double gu = e.g;
    for (const Neighbour& nb : neighbours26()) {
      const CellIndex v = u + nb.d;
      const double cv = costs.cost(v);
      if (cv == CostMap::kInf) continue;
      const double g = gu + costs.edgeCost(u, cu, v, cv);
      Node* m = nodes.insert(packCell(v), Node{}).first;
      if (m->closed || g >= m->g) continue;
      m->g = g;
      m->parent = e.key;
      open.push({g + h(v), g, packCell(v)});
    }
  }
  if (!found) {
    const bool capped = stats_.expanded > config_.max_expansions;
    stats_.result = capped ? PlanResult::kExpansionCap : PlanResult::kUnreachable;
    stats_.reason = capped ? "A*: expansion cap " + std::to_string(config_.max_expansions) +
                                 " reached"
                           : "A*: goal unreachable inside the search bound";
    return false;
  }
  std::vector<CellIndex> cells;
  for (std::uint64_t k = goal_key; k != map_core::kNoKey; k = nodes.find(k)->parent)
    cells.push_back(unpackCell(k));
  std::reverse(cells.begin(), cells.end());
  stats_.path_cells = cells.size();
  out.cost = nodes.find(goal_key)->g;
  buildWaypoints(costs, cells, start_W, goal_W, stats_.start_snapped, stats_.goal_snapped, config_.simplify, out);
  stats_.result = PlanResult::kOk;
  return true;
}

}  // namespace mcq::planner
