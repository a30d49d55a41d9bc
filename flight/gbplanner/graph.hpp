#pragma once
// An undirected graph of points in space with edge lengths, and Dijkstra's
// shortest paths from one vertex (the local graph's root, the global graph's
// vertex nearest the vehicle).
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace mcq::gbplanner {

using VertexId = std::size_t;
inline constexpr VertexId kNoVertex = std::numeric_limits<VertexId>::max();

struct Vertex {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double gain = 0.0;          // volumetric gain (gain.hpp), 0 until computed
  bool frontier = false;      // enough unknown in view (gain.hpp)
  bool gain_known = false;
};

struct ShortestPaths {
  VertexId source = kNoVertex;
  std::vector<double> dist_m;        // infinity: not reachable
  std::vector<VertexId> parent;      // kNoVertex for the source and unreachable vertices
};

class Graph {
 public:
  VertexId addVertex(const Eigen::Vector3d& p_W);
  void addEdge(VertexId a, VertexId b);  // length = distance; no duplicates, no loops
  bool hasEdge(VertexId a, VertexId b) const;
  std::size_t size() const { return vertices_.size(); }
  std::size_t edgeCount() const { return edges_; }
  Vertex& vertex(VertexId v) { return vertices_[v]; }
  const Vertex& vertex(VertexId v) const { return vertices_[v]; }
  const std::vector<std::pair<VertexId, double>>& neighbours(VertexId v) const { return adjacency_[v]; }
  // The vertex nearest p_W (kNoVertex if empty); ties: the lower id.
  VertexId nearest(const Eigen::Vector3d& p_W) const;
  // Vertices within radius_m of p_W, in id order.
  std::vector<VertexId> within(const Eigen::Vector3d& p_W, double radius_m) const;
  ShortestPaths dijkstra(VertexId source) const;
  // Vertex ids from the source to v (empty if v is not reachable).
  static std::vector<VertexId> pathTo(const ShortestPaths& sp, VertexId v);

 private:
  std::vector<Vertex> vertices_;
  std::vector<std::vector<std::pair<VertexId, double>>> adjacency_;
  std::size_t edges_ = 0;
};

}  // namespace mcq::gbplanner
