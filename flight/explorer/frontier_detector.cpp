#include "explorer/frontier_detector.hpp"

#include <cstdlib>
#include <string>

#include "explorer/config_error.hpp"

namespace mcq::explorer {

void FrontierDetectorConfig::validate() const {
  const int max_n = use_26_neighbourhood ? 26 : 6;
  if (min_unknown_neighbours < 1 || min_unknown_neighbours > max_n)
    throw ConfigError("explorer config: min_unknown_neighbours must be in [1, " +
                                std::to_string(max_n) + "]");
  if (!(known_radius_m >= 0.0))
    throw ConfigError("explorer config: known_radius_m must be >= 0");
}

std::vector<std::array<int, 3>> neighbourOffsets(bool use_26) {
  std::vector<std::array<int, 3>> out;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const int manhattan = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (manhattan == 0) continue;
        if (!use_26 && manhattan != 1) continue;
        out.push_back({dx, dy, dz});
      }
  return out;
}

std::vector<int> neighbourIndices(bool use_26) {
  std::vector<int> out;
  for (const auto& d : neighbourOffsets(use_26)) out.push_back((d[0] + 1) * 9 + (d[1] + 1) * 3 + (d[2] + 1));
  return out;
}

bool neighbourKey(const octomap::OcTreeKey& k, const std::array<int, 3>& d,
                  octomap::OcTreeKey& out) {
  for (int i = 0; i < 3; ++i) {
    const int v = static_cast<int>(k[i]) + d[static_cast<std::size_t>(i)];
    if (v < 0 || v > 65535) return false;
    out[i] = static_cast<octomap::key_type>(v);
  }
  return true;
}

namespace {

// Alg. 1's test on one cell, whatever form its neighbour list takes (offsets
// or indices into the 27-cell neighbourhood).
template <class Neighbours>
bool isFrontierCellWith(CellStateReader& reader, const octomap::OcTreeKey& key, const Eigen::Vector3d& p_vehicle_W,
                        const FrontierDetectorConfig& cfg, const Neighbours& neighbours, int* unknown_out) {
  if (reader.state(key) != CellState::Free) return false;
  const octomap::point3d c = reader.tree().keyToCoord(key);
  const Eigen::Vector3d p(c.x(), c.y(), c.z());
  // Alg. 1: the sphere of radius r around the vehicle is treated as known.
  if ((p - p_vehicle_W).squaredNorm() < cfg.known_radius_m * cfg.known_radius_m) return false;
  CellState nb[27];
  reader.neighbourhood(key, nb);
  return frontierFromNeighbourhood(nb, cfg, neighbours, unknown_out);
}

}  // namespace

bool isFrontierCell(CellStateReader& reader, const octomap::OcTreeKey& key,
                    const Eigen::Vector3d& p_vehicle_W, const FrontierDetectorConfig& cfg,
                    const std::vector<std::array<int, 3>>& offsets, int* unknown_out) {
  return isFrontierCellWith(reader, key, p_vehicle_W, cfg, offsets, unknown_out);
}

bool isFrontierCell(CellStateReader& reader, const octomap::OcTreeKey& key,
                    const Eigen::Vector3d& p_vehicle_W, const FrontierDetectorConfig& cfg,
                    const std::vector<int>& indices, int* unknown_out) {
  return isFrontierCellWith(reader, key, p_vehicle_W, cfg, indices, unknown_out);
}

bool frontierFromNeighbourhood(const CellState nb[27], const FrontierDetectorConfig& cfg,
                               const std::vector<std::array<int, 3>>& offsets, int* unknown_out) {
  int unknown = 0;
  for (const auto& d : offsets) {
    const CellState s = nb[(d[0] + 1) * 9 + (d[1] + 1) * 3 + (d[2] + 1)];
    if (s == CellState::Occupied) return false;  // Alg. 1: any occupied neighbour rejects
    if (s == CellState::Unknown) ++unknown;
  }
  if (unknown_out) *unknown_out = unknown;
  return unknown >= cfg.min_unknown_neighbours;
}

}  // namespace mcq::explorer
