#include "gbplanner/graph_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mcq::gbplanner {

void GraphPlannerConfig::validate() const {
  local.validate();
  gain.validate();
  global.validate();
  if (!(path_length_penalty >= 0.0)) throw std::invalid_argument("path_length_penalty must be >= 0");
  if (!(path_direction_penalty >= 0.0)) throw std::invalid_argument("path_direction_penalty must be >= 0");
  if (!(traverse_length_max_m > 0.0)) throw std::invalid_argument("traverse_length_max_m must be > 0");
  if (max_low_gain_iters < 1) throw std::invalid_argument("max_low_gain_iters must be >= 1");
}

GraphPlanner::GraphPlanner(const GraphPlannerConfig& config)
    : config_((config.validate(), config)), rng_(config.seed), global_(config.global) {}

std::vector<Eigen::Vector3d> cutPath(const std::vector<Eigen::Vector3d>& path_W, double length_m) {
  std::vector<Eigen::Vector3d> out;
  if (path_W.empty()) return out;
  out.push_back(path_W.front());
  double left = length_m;
  for (std::size_t i = 1; i < path_W.size(); ++i) {
    const double seg = (path_W[i] - path_W[i - 1]).norm();
    if (seg >= left) {
      out.push_back(path_W[i - 1] + (path_W[i] - path_W[i - 1]) * (seg > 0.0 ? left / seg : 0.0));
      return out;
    }
    out.push_back(path_W[i]);
    left -= seg;
  }
  return out;
}

LocalPlan GraphPlanner::planLocal(MapView& map, const Eigen::Vector3d& p_W, const Eigen::Vector3d& exploring_dir_W,
                                  const std::function<bool(const Eigen::Vector3d&)>& inside) {
  LocalPlan plan;
  last_local_ = buildLocalGraph(map, p_W, config_.local, rng_, inside);
  Graph& g = last_local_.graph;
  plan.vertices = g.size();
  plan.edges = g.edgeCount();
  plan.leaves = last_local_.leaves.size();
  plan.samples = last_local_.samples;
  const double dir_norm = exploring_dir_W.norm();
  struct Scored {
    VertexId leaf;
    double score;
  };
  std::vector<Scored> frontier_leaves;
  VertexId best = kNoVertex;
  for (const VertexId v : last_local_.leaves) {
    Vertex& x = g.vertex(v);
    const VolumetricGain vg = volumetricGain(map, x.p_W, config_.gain);
    x.gain = vg.gain_m3;
    x.frontier = vg.frontier;
    x.gain_known = true;
    double score = x.gain * std::exp(-config_.path_length_penalty * last_local_.paths.dist_m[v]);
    const Eigen::Vector3d d = x.p_W - p_W;
    if (dir_norm > 1e-9 && d.norm() > 1e-9) {
      const double angle = std::acos(std::clamp(d.dot(exploring_dir_W) / (d.norm() * dir_norm), -1.0, 1.0));
      score *= std::exp(-config_.path_direction_penalty * angle);
    }
    if (x.frontier) {
      plan.frontier_found = true;
      frontier_leaves.push_back({v, score});
    }
    if (score > 0.0 && (best == kNoVertex || score > plan.best_score)) {
      best = v;
      plan.best_score = score;
      plan.best_gain_m3 = x.gain;
    }
  }
  // GBPlanner's count: up on a round without a frontier, down on one with.
  if (!plan.frontier_found || plan.best_score <= 0.0) ++low_gain_iters_;
  else if (low_gain_iters_ > 0) --low_gain_iters_;
  // The frontier leaves, best first, into the global graph.
  std::stable_sort(frontier_leaves.begin(), frontier_leaves.end(),
                   [](const Scored& a, const Scored& b) { return a.score > b.score; });
  if (frontier_leaves.size() > config_.max_global_frontiers_per_iteration)
    frontier_leaves.resize(config_.max_global_frontiers_per_iteration);
  global_.addOdometry(map, p_W);
  for (const Scored& s : frontier_leaves) {
    std::vector<Eigen::Vector3d> path;
    for (const VertexId u : Graph::pathTo(last_local_.paths, s.leaf)) path.push_back(g.vertex(u).p_W);
    global_.addFrontierPath(path, g.vertex(s.leaf).gain);
  }
  if (best == kNoVertex) return plan;
  std::vector<Eigen::Vector3d> full;
  for (const VertexId u : Graph::pathTo(last_local_.paths, best)) full.push_back(g.vertex(u).p_W);
  plan.path_W = cutPath(full, config_.traverse_length_max_m);
  plan.goal_W = plan.path_W.back();
  plan.ok = plan.path_W.size() >= 2;
  return plan;
}

std::optional<GlobalTarget> GraphPlanner::planGlobal(MapView& map, const Eigen::Vector3d& p_W) {
  low_gain_iters_ = 0;
  global_.addOdometry(map, p_W);
  return global_.bestTarget(map, p_W, config_.gain);
}

}  // namespace mcq::gbplanner
