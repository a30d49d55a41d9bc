#pragma once
// A cluster's view point with the vehicle's clearance. The view point (the
// free cell at the cluster centroid, docs/explorer.md) is often within a
// vehicle radius of a wall: frontier clusters lie along the edge of the known
// space, and in a tube that edge runs along the walls and the ceiling (the
// lidar's vertical blind zone). Such a goal is not a place the vehicle can be:
// D*+ snaps it to a traversable cell up to 2 m away, the APF holds the vehicle
// off the wall, and the vehicle may then never come within Alg. 1's known
// radius of the cluster's cells, so it circles under a frontier that does not
// go away (straight tube: 14 s of a 40 s plan spent so, under the ceiling).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "explorer/cell_state.hpp"

namespace mcq::explorer {

class ViewPointClearance {
 public:
  /// clearance_m: no occupied cell centre within clearance_m + resolution/2 (the
  /// wall surface lies half a cell in front of it, as in the D*+ cost layer);
  /// max_shift_m: how far the view point may move to find it. 0 = off.
  ViewPointClearance(double clearance_m, double max_shift_m, double resolution_m);

  bool enabled() const { return !sphere_.empty(); }
  /// From start (a free cell), steps one cell at a time away from the occupied
  /// cells within the clearance (their offsets weighted towards the nearest)
  /// until a free cell has the clearance; false if none within max_shift_m
  /// (the caller keeps start). Integer arithmetic only: the same map gives the
  /// same view point in every build.
  /// Not for concurrent calls on one object (nor on one reader).
  bool find(CellStateReader& reader, const octomap::OcTreeKey& start, octomap::OcTreeKey& out) const;

 private:
  struct Offset {
    int dx, dy, dz, d2;
  };
  /// The occupied cells around one query's start as columns along z, each 8^3
  /// block copied once per query (view_point.cpp).
  class Columns;
  struct Scratch {
    std::vector<std::uint64_t> cols, rows;
    std::vector<std::uint8_t> loaded;
  };
  /// The push of the occupied cells within the clearance of k (each offset o
  /// adds -(r2 - d2(o)) o), false if there is none: one word per row (x, y) of
  /// the sphere's disc, rows with no occupied cell skipped; the same integer sum
  /// as over sphere_ cell by cell (pushByCells: a state() lookup each, ~55
  /// instructions a cell, ~82k a query on the flight's bench), in any order.
  bool pushFrom(Columns& cols, const int k[3], std::int64_t push[3]) const;
  /// The same sum cell by cell, for queries wider than 64 cells (a clearance
  /// plus shift beyond ~6 m at 0.2 m cells).
  bool pushByCells(CellStateReader& reader, const int k[3], std::int64_t push[3]) const;

  std::vector<Offset> sphere_;  // offsets closer than the clearance radius
  std::vector<int> z_half_;     // per (dx, dy) of the cube: largest |dz| in sphere_, -1 if none
  std::vector<int> y_half_;     // per dx: largest |dy| in sphere_, -1 if none
  int r2_ = 0;                  // clearance radius squared, in (half cells)^2 units
  int reach_ = 0;               // max |offset| per axis, cells
  int max_steps_ = 0;
  // Reused by every query (find() already needs the reader exclusively).
  mutable Scratch scratch_;
};

}  // namespace mcq::explorer
