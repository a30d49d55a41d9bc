#include "gbplanner/global_graph.hpp"

#include <cmath>
#include <stdexcept>

#include "gbplanner/local_graph.hpp"

namespace mcq::gbplanner {

void GlobalGraphConfig::validate() const {
  if (!(odom_dist_m > 0.0)) throw std::invalid_argument("global.odom_dist_m must be > 0");
  if (!(merge_radius_m >= 0.0)) throw std::invalid_argument("global.merge_radius_m must be >= 0");
  if (!(connect_range_m > 0.0)) throw std::invalid_argument("global.connect_range_m must be > 0");
  if (!(path_length_penalty >= 0.0)) throw std::invalid_argument("global.path_length_penalty must be >= 0");
}

VertexId GlobalGraph::addOrMerge(const Eigen::Vector3d& p_W) {
  const VertexId n = graph_.nearest(p_W);
  if (n != kNoVertex && (graph_.vertex(n).p_W - p_W).norm() <= config_.merge_radius_m) return n;
  return graph_.addVertex(p_W);
}

VertexId GlobalGraph::addOdometry(MapView& map, const Eigen::Vector3d& p_W) {
  if (last_odom_ != kNoVertex && (graph_.vertex(last_odom_).p_W - p_W).norm() < config_.odom_dist_m) return last_odom_;
  const VertexId v = graph_.addVertex(p_W);
  if (last_odom_ != kNoVertex) graph_.addEdge(last_odom_, v);  // flown
  for (const VertexId u : graph_.within(p_W, config_.connect_range_m))
    if (u != v && u != last_odom_ && !graph_.hasEdge(u, v) && edgeAdmissible(map, p_W, graph_.vertex(u).p_W, 0.6))
      graph_.addEdge(u, v);
  last_odom_ = v;
  return v;
}

void GlobalGraph::addFrontierPath(const std::vector<Eigen::Vector3d>& path_W, double gain_m3) {
  if (path_W.size() < 2 || last_odom_ == kNoVertex) return;
  VertexId prev = last_odom_;
  for (std::size_t i = 1; i < path_W.size(); ++i) {
    const VertexId v = addOrMerge(path_W[i]);
    graph_.addEdge(prev, v);
    prev = v;
  }
  Vertex& f = graph_.vertex(prev);
  f.frontier = true;
  f.gain_known = true;
  f.gain = std::max(f.gain, gain_m3);
}

std::size_t GlobalGraph::frontierCount() const {
  std::size_t n = 0;
  for (VertexId v = 0; v < graph_.size(); ++v) n += graph_.vertex(v).frontier ? 1 : 0;
  return n;
}

std::optional<GlobalTarget> GlobalGraph::bestTarget(MapView& map, const Eigen::Vector3d& p_W, const GainConfig& gain) {
  for (VertexId v = 0; v < graph_.size(); ++v) {
    Vertex& x = graph_.vertex(v);
    if (!x.frontier) continue;
    const VolumetricGain g = volumetricGain(map, x.p_W, gain);
    x.gain = g.gain_m3;
    x.frontier = g.frontier && g.gain_m3 > 0.0;
  }
  const VertexId source = graph_.nearest(p_W);
  if (source == kNoVertex) return std::nullopt;
  const ShortestPaths sp = graph_.dijkstra(source);
  std::optional<GlobalTarget> best;
  for (VertexId v = 0; v < graph_.size(); ++v) {
    const Vertex& x = graph_.vertex(v);
    if (!x.frontier || !std::isfinite(sp.dist_m[v])) continue;
    const double score = x.gain * std::exp(-config_.path_length_penalty * sp.dist_m[v]);
    if (!best || score > best->score) {
      best = GlobalTarget{v, x.p_W, x.gain, sp.dist_m[v], score, {}};
    }
  }
  if (best)
    for (const VertexId u : Graph::pathTo(sp, best->vertex)) best->path_W.push_back(graph_.vertex(u).p_W);
  return best;
}

std::optional<std::vector<Eigen::Vector3d>> GlobalGraph::pathTo(const Eigen::Vector3d& p_W,
                                                                const Eigen::Vector3d& home_W) const {
  const VertexId s = graph_.nearest(p_W), t = graph_.nearest(home_W);
  if (s == kNoVertex || t == kNoVertex) return std::nullopt;
  const ShortestPaths sp = graph_.dijkstra(s);
  const std::vector<VertexId> ids = Graph::pathTo(sp, t);
  if (ids.empty()) return std::nullopt;
  std::vector<Eigen::Vector3d> out{p_W};
  for (const VertexId u : ids) out.push_back(graph_.vertex(u).p_W);
  out.push_back(home_W);
  return out;
}

}  // namespace mcq::gbplanner
