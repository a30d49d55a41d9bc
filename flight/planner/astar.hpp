#pragma once
// A* on the D*+ cost model, from scratch every call: the baseline that the
// tests and the benchmark hold D*+ against.
#include <Eigen/Core>
#include <cstddef>

#include "planner/cost_map.hpp"
#include "planner/path.hpp"

namespace octomap {
class OcTree;
}

namespace mcq::planner {

class AStarPlanner {
 public:
  struct Config {
    CostConfig cost;
    std::size_t max_expansions = 2'000'000;  // bounded work
    double snap_radius_m = 1.0;              // start/goal snapping to a free cell
    bool simplify = true;                    // line-of-sight shortcut of the output
  };

  explicit AStarPlanner(const Config& config);

  // Builds a fresh cost layer from `map`, then searches.
  bool plan(const octomap::OcTree& map, const Eigen::Vector3d& start_W,
            const Eigen::Vector3d& goal_W, Path& out);
  // Searches on an already built cost layer (search time only).
  bool plan(CostMap& costs, const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
            Path& out);

  const PlanStats& lastStats() const { return stats_; }

 private:
  Config config_;
  CostMap costs_;
  PlanStats stats_;
};

}  // namespace mcq::planner
