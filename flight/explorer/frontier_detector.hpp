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
  /// r of Alg. 1: cells closer than this to the vehicle count as known (r < R). This
  /// is the rule of the paper's text (a frontier within r is marked free); Alg. 1's
  /// line 3 as printed, "Cell.distance() < r", reads the other way round.
  double known_radius_m = 2.0;
  void validate() const;
};

/// Key offsets of the configured neighbourhood (26 or 6 entries).
std::vector<std::array<int, 3>> neighbourOffsets(bool use_26);

/// The same neighbourhood as indices into a 3x3x3 read ((dx+1)*9 + (dy+1)*3 + (dz+1)).
std::vector<int> neighbourIndices(bool use_26);

/// Neighbour key; false if it falls off the key range.
bool neighbourKey(const octomap::OcTreeKey& k, const std::array<int, 3>& d,
                  octomap::OcTreeKey& out);
/// The same for the neighbour at index i of a 3x3x3 read.
inline bool neighbourKey(const octomap::OcTreeKey& k, int i, octomap::OcTreeKey& out) {
  const int d[3] = {i / 9 - 1, (i / 3) % 3 - 1, i % 3 - 1};
  for (int a = 0; a < 3; ++a) {
    const int v = static_cast<int>(k[a]) + d[a];
    if (v < 0 || v > 65535) return false;
    out[a] = static_cast<octomap::key_type>(v);
  }
  return true;
}

/// Alg. 1's neighbour part on a 3x3x3 read (index 13 is the cell itself), for the
/// neighbourhood given by its indices (neighbourIndices): no occupied neighbour,
/// at least n unknown ones. unknown_out receives the count when it is a frontier.
inline bool frontierFromNeighbourhood(const CellState nb[27], const FrontierDetectorConfig& cfg,
                                      const std::vector<int>& indices, int* unknown_out) {
  int unknown = 0;
  bool occupied = false;
  for (const int i : indices) {
    occupied = occupied || nb[i] == CellState::Occupied;  // Alg. 1: any occupied neighbour rejects
    unknown += nb[i] == CellState::Unknown ? 1 : 0;
  }
  if (occupied) return false;
  if (unknown_out) *unknown_out = unknown;
  return unknown >= cfg.min_unknown_neighbours;
}

/// Alg. 1 for one cell with the neighbourhood given by its indices.
bool isFrontierCell(CellStateReader& reader, const octomap::OcTreeKey& key,
                    const Eigen::Vector3d& p_vehicle_W, const FrontierDetectorConfig& cfg,
                    const std::vector<int>& indices, int* unknown_out = nullptr);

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
