#pragma once
// A graph-based exploration planner after GBPlanner (Dang, Tranzatto,
// Khattak, Mascarich, Alexis, Hutter: "Graph-based subterranean exploration
// path planning using aerial and legged robots", J. Field Robotics 2020).
// Plain C++: no middleware, no clock; the random samples come from a seeded
// generator, so the same map and calls give the same plans.
//
// One local iteration (planLocal): build the local random geometric graph
// around the vehicle (local_graph.hpp), compute the volumetric gain of its
// leaves (gain.hpp; published leafs_only_for_volumetric_gain), score each
// root-to-leaf path by
//     gain(leaf) * exp(-path_length_penalty * length) * exp(-path_direction_penalty * angle)
// (the exponential discounts of the paper's exploration gain; angle: between
// the path's overall direction and the exploring direction, the direction of
// the previous path), take the best and cut it to traverse_length_max. The
// frontier leaves' paths go into the global graph. After max_low_gain_iters
// iterations in a row that found no frontier vertex (GBPlanner counts down on
// a good one), the local gain is exhausted: planGlobal gives the global
// graph's best frontier vertex to re-position to.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "gbplanner/gain.hpp"
#include "gbplanner/global_graph.hpp"
#include "gbplanner/local_graph.hpp"
#include "gbplanner/map_view.hpp"
#include "gbplanner/rng.hpp"

namespace mcq::gbplanner {

struct GraphPlannerConfig {
  LocalGraphConfig local;
  GainConfig gain;
  GlobalGraphConfig global;
  double path_length_penalty = 0.01;    // published (cave_exploration), 1/m
  double path_direction_penalty = 0.2;  // published, 1/rad here
  double traverse_length_max_m = 5.0;   // published: the best path is cut to this for traversal
  int max_low_gain_iters = 4;           // GBPlanner's (gbplanner v1: 4 consecutive rounds)
  std::size_t max_global_frontiers_per_iteration = 10;  // frontier leaves added per iteration, best first
  std::uint64_t seed = 1;
  void validate() const;
};

struct LocalPlan {
  bool ok = false;               // a path of positive gain
  bool frontier_found = false;   // some leaf sees a frontier
  double best_score = 0.0;
  double best_gain_m3 = 0.0;
  std::vector<Eigen::Vector3d> path_W;   // root .. best leaf, cut to traverse_length_max
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // path_W.back()
  std::size_t vertices = 0, edges = 0, leaves = 0, samples = 0;
};

class GraphPlanner {
 public:
  explicit GraphPlanner(const GraphPlannerConfig& config = {});

  // Every scan: the vehicle's track into the global graph.
  void addOdometry(MapView& map, const Eigen::Vector3d& p_W) { global_.addOdometry(map, p_W); }
  // exploring_dir_W: zero = none yet (then the direction term is 1).
  LocalPlan planLocal(MapView& map, const Eigen::Vector3d& p_W, const Eigen::Vector3d& exploring_dir_W,
                      const std::function<bool(const Eigen::Vector3d&)>& inside = {});
  // The local gain is exhausted (max_low_gain_iters low-gain iterations): re-position.
  bool localExhausted() const { return low_gain_iters_ >= config_.max_low_gain_iters; }
  std::optional<GlobalTarget> planGlobal(MapView& map, const Eigen::Vector3d& p_W);
  std::optional<std::vector<Eigen::Vector3d>> pathHome(const Eigen::Vector3d& p_W, const Eigen::Vector3d& home_W) const {
    return global_.pathTo(p_W, home_W);
  }
  const GlobalGraph& globalGraph() const { return global_; }
  const LocalGraph& lastLocalGraph() const { return last_local_; }
  const GraphPlannerConfig& config() const { return config_; }

 private:
  GraphPlannerConfig config_;
  Rng rng_;
  GlobalGraph global_;
  LocalGraph last_local_;
  int low_gain_iters_ = 0;
};

// The points of path_W up to length_m along it (the cut end interpolated).
std::vector<Eigen::Vector3d> cutPath(const std::vector<Eigen::Vector3d>& path_W, double length_m);

}  // namespace mcq::gbplanner
