#include "gbplanner/graph.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>

#include "gbplanner/map_view.hpp"

namespace mcq::gbplanner {

CellIndex3 cellIndexOf(const Eigen::Vector3d& p_W, double resolution_m) {
  return {static_cast<std::int64_t>(std::floor(p_W.x() / resolution_m)),
          static_cast<std::int64_t>(std::floor(p_W.y() / resolution_m)),
          static_cast<std::int64_t>(std::floor(p_W.z() / resolution_m))};
}

VertexId Graph::addVertex(const Eigen::Vector3d& p_W) {
  vertices_.push_back(Vertex{p_W});
  adjacency_.emplace_back();
  return vertices_.size() - 1;
}

bool Graph::hasEdge(VertexId a, VertexId b) const {
  for (const auto& [n, len] : adjacency_[a])
    if (n == b) return true;
  return false;
}

void Graph::addEdge(VertexId a, VertexId b) {
  if (a == b || hasEdge(a, b)) return;
  const double len = (vertices_[a].p_W - vertices_[b].p_W).norm();
  adjacency_[a].emplace_back(b, len);
  adjacency_[b].emplace_back(a, len);
  ++edges_;
}

VertexId Graph::nearest(const Eigen::Vector3d& p_W) const {
  VertexId best = kNoVertex;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (VertexId v = 0; v < vertices_.size(); ++v) {
    const double d2 = (vertices_[v].p_W - p_W).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = v;
    }
  }
  return best;
}

std::vector<VertexId> Graph::within(const Eigen::Vector3d& p_W, double radius_m) const {
  std::vector<VertexId> out;
  const double r2 = radius_m * radius_m;
  for (VertexId v = 0; v < vertices_.size(); ++v)
    if ((vertices_[v].p_W - p_W).squaredNorm() <= r2) out.push_back(v);
  return out;
}

ShortestPaths Graph::dijkstra(VertexId source) const {
  ShortestPaths sp;
  sp.source = source;
  sp.dist_m.assign(vertices_.size(), std::numeric_limits<double>::infinity());
  sp.parent.assign(vertices_.size(), kNoVertex);
  if (source >= vertices_.size()) return sp;
  using Item = std::pair<double, VertexId>;  // ties: the lower id first (deterministic)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  sp.dist_m[source] = 0.0;
  open.emplace(0.0, source);
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > sp.dist_m[v]) continue;
    for (const auto& [n, len] : adjacency_[v]) {
      const double nd = d + len;
      if (nd < sp.dist_m[n]) {
        sp.dist_m[n] = nd;
        sp.parent[n] = v;
        open.emplace(nd, n);
      }
    }
  }
  return sp;
}

std::vector<VertexId> Graph::pathTo(const ShortestPaths& sp, VertexId v) {
  std::vector<VertexId> path;
  if (v >= sp.dist_m.size() || !std::isfinite(sp.dist_m[v])) return path;
  for (VertexId u = v; u != kNoVertex; u = sp.parent[u]) path.push_back(u);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace mcq::gbplanner
