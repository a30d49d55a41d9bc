#pragma once
// GBPlanner's global graph (Dang et al. 2020, Sec. "Global planner"): kept
// for the whole mission; it holds the vehicle's track (a vertex every
// odom_dist_m) and, from every local iteration, the paths to the local
// graph's frontier vertices (published add_only_frontiers_to_global_graph).
// When the local gain is exhausted the vehicle re-positions to the frontier
// vertex of best gain discounted by its path length on this graph; homing
// follows its shortest path to the first vertex (the take-off point).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "gbplanner/gain.hpp"
#include "gbplanner/graph.hpp"
#include "gbplanner/map_view.hpp"

namespace mcq::gbplanner {

struct GlobalGraphConfig {
  double odom_dist_m = 1.0;        // published global_graph_odom_dist
  double merge_radius_m = 0.5;     // a new vertex this close to one kept is that one (published clustering_radius)
  double connect_range_m = 4.0;    // loop closures to kept vertices (the local nearest_range)
  double path_length_penalty = 0.01;  // exp(-lambda * path length) of a re-position target, 1/m
  void validate() const;
};

struct GlobalTarget {
  VertexId vertex = kNoVertex;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double gain_m3 = 0.0;
  double path_length_m = 0.0;
  double score = 0.0;
  std::vector<Eigen::Vector3d> path_W;  // along the global graph, from the vertex nearest the vehicle
};

class GlobalGraph {
 public:
  explicit GlobalGraph(const GlobalGraphConfig& config = {}) : config_(config) { config_.validate(); }

  // The vehicle is at p_W: a vertex every odom_dist_m of track, joined to the
  // previous one (flown) and to kept vertices within connect_range_m by
  // admissible edges. Returns the vertex nearest the vehicle.
  VertexId addOdometry(MapView& map, const Eigen::Vector3d& p_W);
  // A path of the local graph (admissible edges) from the vehicle; the last
  // point is a frontier vertex of the given gain. Joined at the vertex of the
  // vehicle (the last odometry vertex).
  void addFrontierPath(const std::vector<Eigen::Vector3d>& path_W, double gain_m3);
  // Re-evaluates the frontier vertices' gain on the map (they may have been
  // seen since), drops the spent ones, and returns the best by
  // gain * exp(-lambda * path length) from p_W; none if no frontier vertex is
  // reachable.
  std::optional<GlobalTarget> bestTarget(MapView& map, const Eigen::Vector3d& p_W, const GainConfig& gain);
  // Shortest path from the vertex nearest p_W to the vertex nearest home_W,
  // then home_W; none if the graph does not join them.
  std::optional<std::vector<Eigen::Vector3d>> pathTo(const Eigen::Vector3d& p_W, const Eigen::Vector3d& home_W) const;

  const Graph& graph() const { return graph_; }
  std::size_t frontierCount() const;

 private:
  VertexId addOrMerge(const Eigen::Vector3d& p_W);

  GlobalGraphConfig config_;
  Graph graph_;
  VertexId last_odom_ = kNoVertex;
};

}  // namespace mcq::gbplanner
