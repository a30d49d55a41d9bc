#pragma once
// The local random geometric graph of GBPlanner (Dang et al. 2020, Sec.
// "Local planner"): vertices sampled uniformly in a box around the vehicle,
// each joined to the nearest vertex (steered to at most edge_length_max) and
// to every vertex within nearest_range by collision-free edges
// (segmentAdmissible), rooted at the vehicle. Dijkstra's shortest paths from
// the root; the leaves of that tree are the candidate path ends.
#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "gbplanner/graph.hpp"
#include "gbplanner/map_view.hpp"
#include "gbplanner/rng.hpp"

namespace mcq::gbplanner {

// Published values (gbplanner_ros, config/uav/gz/cave_exploration/gbplanner_config.yaml).
struct LocalGraphConfig {
  Eigen::Vector3d box_half_m{15.0, 15.0, 10.0};  // Local: min_val [-15, -15, -10], max_val [15, 15, 10]
  std::size_t num_vertices_max = 400;
  std::size_t num_edges_max = 7000;
  std::size_t num_loops_cutoff = 2000;   // samples in a row that add no vertex
  std::size_t num_loops_max = 7000;      // samples at most
  double edge_length_min_m = 0.2;
  double edge_length_max_m = 4.0;
  double nearest_range_m = 4.0;
  // The vehicle is where it is: edges from the root are checked from this
  // far along only (the APF, not the graph, keeps it off a wall it is near).
  double root_free_m = 0.6;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct LocalGraph {
  Graph graph;                  // vertex 0 is the root (the vehicle)
  ShortestPaths paths;          // from the root
  std::vector<VertexId> leaves; // reachable, no child in the shortest-path tree, not the root
  std::size_t samples = 0;      // samples drawn
};

// inside: points the planner may go to (the plan's geofence); all if empty.
LocalGraph buildLocalGraph(MapView& map, const Eigen::Vector3d& root_W, const LocalGraphConfig& config, Rng& rng,
                           const std::function<bool(const Eigen::Vector3d&)>& inside = {});

// Edge check of the graphs: from the root only beyond free_from_a_m.
bool edgeAdmissible(MapView& map, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double free_from_a_m);

}  // namespace mcq::gbplanner
