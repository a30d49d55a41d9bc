#pragma once
// Frontier test of paper Alg. 1 for one cell, and the neighbourhood offsets.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "explorer/cell_state.hpp"

namespace mcq::explorer {

struct FrontierDetectorConfig {
  /// n of Alg. 1. The paper counts "unknown or free" neighbours and rejects any
  /// occupied one; once occupied neighbours are excluded that count is always the
  /// whole neighbourhood, so here n is the number of UNKNOWN neighbours a free cell
  /// needs (n = 1 is the classical frontier; larger n ignores thin slivers).
  int min_unknown_neighbours = 3;
  /// 26-neighbourhood (true) or 6-neighbourhood (false).
  bool use_26_neighbourhood = true;
  /// r of Alg. 1: cells closer than this to the vehicle count as known (r < R).
  double known_radius_m = 2.0;
  void validate() const;
};

/// Key offsets of the configured neighbourhood (26 or 6 entries).
std::vector<std::array<int, 3>> neighbourOffsets(bool use_26);

/// Neighbour key; false if it falls off the key range.
bool neighbourKey(const octomap::OcTreeKey& k, const std::array<int, 3>& d,
                  octomap::OcTreeKey& out);

/// Alg. 1's neighbour part on a neighbourhood read by CellStateReader::neighbourhood
/// (index 13 is the cell itself): no occupied neighbour, at least n unknown ones.
bool frontierFromNeighbourhood(const CellState nb[27], const FrontierDetectorConfig& cfg,
                               const std::vector<std::array<int, 3>>& offsets, int* unknown_out);

/// Alg. 1 for one cell: free, at least r from p_vehicle_W, no occupied neighbour,
/// at least n unknown neighbours. unknown_out (optional) receives the number of
/// unknown neighbours when the cell is a frontier.
bool isFrontierCell(CellStateReader& reader, const octomap::OcTreeKey& key,
                    const Eigen::Vector3d& p_vehicle_W, const FrontierDetectorConfig& cfg,
                    const std::vector<std::array<int, 3>>& offsets, int* unknown_out = nullptr);

}  // namespace mcq::explorer
