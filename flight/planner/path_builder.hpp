#pragma once
// Turns a grid cell path into waypoints for the position controller, with a
// line-of-sight shortcut over known-free cells.
#include <vector>

#include "planner/cost_map.hpp"
#include "planner/path.hpp"

namespace mcq::planner {

// Greedy shortcut: from waypoint i jump to the farthest later cell j such
// that the straight segment only crosses known-free, traversable cells whose
// cost is no higher than the worst cell of the original sub-path i..j (so a
// shortcut never trades the risk layer's clearance for length).
std::vector<CellIndex> shortcutCells(CostMap& costs, const std::vector<CellIndex>& cells);

// True if the segment between the cell centres of a and b only crosses
// known-free traversable cells with cost <= max_cost.
bool lineOfSight(CostMap& costs, const CellIndex& a, const CellIndex& b, double max_cost);

// Fills out.waypoints_W: start_W, the start cell centre if the start was
// snapped, the following (optionally shortcut) cell centres, and goal_W in
// place of the last centre when the goal was not snapped.
void buildWaypoints(CostMap& costs, const std::vector<CellIndex>& cells,
                    const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                    bool start_snapped, bool goal_snapped, bool simplify, Path& out);

}  // namespace mcq::planner
