#pragma once
// Free-space ray tracing in OcTree key space (Amanatides & Woo voxel walk) that runs
// from the end point back to the sensor and may stop where it joins cells an earlier
// ray of the same scan already cleared: near the sensor all rays of a scan run
// through the same few cells, so walking them again adds nothing but time.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "mapping/dense_cell_set.hpp"


namespace mcq::mapping {

struct RayTraceStats {
  std::uint64_t cells_visited = 0;
  std::uint64_t rays_stopped_early = 0;
};

class RayTracer {
 public:
  /// resolution_m: map resolution; tree_max_val: OcTree key offset (32768 at depth 16).
  RayTracer(double resolution_m, unsigned tree_max_val)
      : resolution_m_(resolution_m),
        inv_resolution_(1.0 / resolution_m),
        tree_max_val_(static_cast<int>(tree_max_val)) {}

  /// Inserts the cells from origin_W (included) to end_W (excluded) into free_keys,
  /// the same cells as OcTree::computeRayKeys. With stop_after_seen > 0 the walk
  /// (end to origin) stops after that many consecutive cells already in free_keys.
  /// CellSet: FlatKeySet or DenseCellSet (bool insert(std::uint64_t packed_key)).
  template <class CellSet>
  void trace(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W, int stop_after_seen,
             CellSet& free_keys, RayTraceStats& stats) const;

 private:
  double resolution_m_;
  double inv_resolution_;
  int tree_max_val_;
};

template <class CellSet>
void RayTracer::trace(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W,
                      int stop_after_seen, CellSet& free_keys, RayTraceStats& stats) const {
  // Cell indices relative to the key offset (OcTree::coordToKey = floor(x/res) + max_val).
  int cur[3], goal[3], step[3];
  double t_max[3], t_delta[3];
  const Eigen::Vector3d dir = origin_W - end_W;  // walk end -> origin
  const double len = dir.norm();
  for (int i = 0; i < 3; ++i) {
    cur[i] = static_cast<int>(std::floor(end_W[i] * inv_resolution_));
    goal[i] = static_cast<int>(std::floor(origin_W[i] * inv_resolution_));
  }
  auto packed = [this](const int c[3]) {
    return static_cast<std::uint64_t>(c[0] + tree_max_val_) |
           (static_cast<std::uint64_t>(c[1] + tree_max_val_) << 16) |
           (static_cast<std::uint64_t>(c[2] + tree_max_val_) << 32);
  };
  if (cur[0] == goal[0] && cur[1] == goal[1] && cur[2] == goal[2]) return;  // same cell
  if (len <= 0.0) return;
  for (int i = 0; i < 3; ++i) {
    const double d = dir[i] / len;
    if (d > 0.0) {
      step[i] = 1;
      t_max[i] = ((cur[i] + 1) * resolution_m_ - end_W[i]) / d;
      t_delta[i] = resolution_m_ / d;
    } else if (d < 0.0) {
      step[i] = -1;
      t_max[i] = (cur[i] * resolution_m_ - end_W[i]) / d;
      t_delta[i] = -resolution_m_ / d;
    } else {
      step[i] = 0;
      t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
    }
  }
  int seen_run = 0;
  // Bound the walk: a ray crosses at most |d0|+|d1|+|d2| cell borders.
  int budget = std::abs(goal[0] - cur[0]) + std::abs(goal[1] - cur[1]) +
               std::abs(goal[2] - cur[2]) + 3;
  // The packed key (and, for a bitmap, the bit index) change by a constant per step.
  std::uint64_t key = packed(cur);
  const std::uint64_t goal_key = packed(goal);
  std::int64_t key_step[3], idx_step[3] = {0, 0, 0};
  std::size_t idx = 0;
  constexpr bool kDense = std::is_same_v<CellSet, DenseCellSet>;
  bool dense = false;
  if constexpr (kDense) {
    dense = free_keys.usesBitmap();
    if (dense) idx = free_keys.indexOf(key);
  }
  for (int i = 0; i < 3; ++i) {
    key_step[i] = static_cast<std::int64_t>(step[i]) * (std::int64_t{1} << (16 * i));
    if constexpr (kDense) {
      if (dense) idx_step[i] = step[i] * static_cast<std::int64_t>(free_keys.stride(i));
    }
  }
  while (budget-- > 0) {
    // Axis of the nearest border, written so the compiler can use conditional
    // moves: which axis comes next is close to random, a branch would mispredict.
    const bool c01 = t_max[0] < t_max[1];
    const double m01 = c01 ? t_max[0] : t_max[1];
    const int a01 = c01 ? 0 : 1;
    const int a = m01 < t_max[2] ? a01 : 2;
    if (t_max[a] > len) break;  // next border lies beyond the origin (rounding)
    t_max[a] += t_delta[a];
    key = static_cast<std::uint64_t>(static_cast<std::int64_t>(key) + key_step[a]);
    ++stats.cells_visited;
    bool is_new;
    if constexpr (kDense) {
      if (dense) {
        idx = static_cast<std::size_t>(static_cast<std::int64_t>(idx) + idx_step[a]);
        is_new = free_keys.insertIndexed(idx, key);
      } else {
        is_new = free_keys.insert(key);
      }
    } else {
      is_new = free_keys.insert(key);
    }
    if (key == goal_key) return;
    if (stop_after_seen > 0) {
      seen_run = is_new ? 0 : seen_run + 1;
      if (seen_run >= stop_after_seen) {
        ++stats.rays_stopped_early;
        return;
      }
    }
  }
  free_keys.insert(goal_key);
}

}  // namespace mcq::mapping
