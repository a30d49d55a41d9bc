#include "gbplanner/local_graph.hpp"

#include <stdexcept>

#include "gbplanner/edge_check.hpp"

namespace mcq::gbplanner {

void LocalGraphConfig::validate() const {
  if (!(box_half_m.array() > 0.0).all()) throw std::invalid_argument("local.box_half_m must be > 0");
  if (num_vertices_max < 2) throw std::invalid_argument("local.num_vertices_max must be >= 2");
  if (!(edge_length_min_m >= 0.0 && edge_length_max_m > edge_length_min_m))
    throw std::invalid_argument("local.edge_length_max_m must be > edge_length_min_m >= 0");
  if (!(nearest_range_m > 0.0)) throw std::invalid_argument("local.nearest_range_m must be > 0");
  if (!(root_free_m >= 0.0)) throw std::invalid_argument("local.root_free_m must be >= 0");
}

bool edgeAdmissible(MapView& map, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double free_from_a_m) {
  const double len = (b_W - a_W).norm();
  if (free_from_a_m <= 0.0) return segmentAdmissible(map, a_W, b_W);
  if (len <= free_from_a_m) return map.fits(b_W);
  return segmentAdmissible(map, a_W + (b_W - a_W) * (free_from_a_m / len), b_W);
}

LocalGraph buildLocalGraph(MapView& map, const Eigen::Vector3d& root_W, const LocalGraphConfig& c, Rng& rng,
                           const std::function<bool(const Eigen::Vector3d&)>& inside) {
  LocalGraph lg;
  Graph& g = lg.graph;
  g.addVertex(root_W);
  const auto edge_ok = [&](VertexId a, const Eigen::Vector3d& b) {
    return edgeAdmissible(map, g.vertex(a).p_W, b, a == 0 ? c.root_free_m : 0.0);
  };
  std::size_t since_new = 0;
  while (lg.samples < c.num_loops_max && since_new < c.num_loops_cutoff && g.size() < c.num_vertices_max &&
         g.edgeCount() < c.num_edges_max) {
    ++lg.samples;
    ++since_new;
    Eigen::Vector3d s;
    for (int a = 0; a < 3; ++a) s[a] = root_W[a] + rng.uniform(-c.box_half_m[a], c.box_half_m[a]);
    const VertexId n = g.nearest(s);
    Eigen::Vector3d d = s - g.vertex(n).p_W;
    const double len = d.norm();
    if (len < c.edge_length_min_m) continue;
    if (len > c.edge_length_max_m) s = g.vertex(n).p_W + d * (c.edge_length_max_m / len);
    if (inside && !inside(s)) continue;
    if (!map.fits(s) || !edge_ok(n, s)) continue;
    const VertexId v = g.addVertex(s);
    g.addEdge(n, v);
    since_new = 0;
    for (const VertexId u : g.within(s, c.nearest_range_m)) {
      if (u == v || u == n || g.edgeCount() >= c.num_edges_max) continue;
      if ((g.vertex(u).p_W - s).norm() < c.edge_length_min_m) continue;
      if (edge_ok(u, s)) g.addEdge(u, v);
    }
  }
  lg.paths = g.dijkstra(0);
  std::vector<bool> has_child(g.size(), false);
  for (VertexId v = 1; v < g.size(); ++v)
    if (lg.paths.parent[v] != kNoVertex) has_child[lg.paths.parent[v]] = true;
  for (VertexId v = 1; v < g.size(); ++v)
    if (std::isfinite(lg.paths.dist_m[v]) && !has_child[v]) lg.leaves.push_back(v);
  return lg;
}

}  // namespace mcq::gbplanner
