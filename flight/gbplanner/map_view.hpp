#pragma once
// What the graph-based planner needs of a map: the state of a point's cell
// and whether the vehicle fits at a point (known free, with the planner's
// clearance from occupied cells). The flight gives these from its OctoMap and
// the D*+ cost layer (autonomy/graph_based_strategy.cpp); OctreeView
// (octree_view.hpp) is a plain OctoMap implementation.
#include <cstdint>

#include <Eigen/Core>

namespace mcq::gbplanner {

enum class Occupancy : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };

class MapView {
 public:
  virtual ~MapView() = default;
  virtual double resolution() const = 0;
  // State of the map cell holding p_W.
  virtual Occupancy state(const Eigen::Vector3d& p_W) = 0;
  // The vehicle may be at p_W: its cell is known free and no occupied cell
  // is closer than the clearance.
  virtual bool fits(const Eigen::Vector3d& p_W) = 0;
};

// Integer index of the map cell holding p_W (cells of edge resolution_m).
struct CellIndex3 {
  std::int64_t x, y, z;
  bool operator==(const CellIndex3& o) const { return x == o.x && y == o.y && z == o.z; }
};
CellIndex3 cellIndexOf(const Eigen::Vector3d& p_W, double resolution_m);

}  // namespace mcq::gbplanner
