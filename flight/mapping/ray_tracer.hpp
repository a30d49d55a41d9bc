#pragma once
// Free-space ray tracing in OcTree key space (Amanatides & Woo voxel walk) from the
// end point back to the sensor, marking cells in a ScanBricks bitmap. The walk keeps
// the cell's Morton code and steps it along an axis with a masked add, so a step is
// a few register operations and one OR into a cache line; the brick is looked up
// only when the walk leaves it (at most one step in 16 per axis).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include <Eigen/Core>

#include "map_core/keys.hpp"
#include "mapping/scan_bricks.hpp"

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

  /// Marks free the cells from origin_W (included) to end_W (excluded), the same
  /// cells as OcTree::computeRayKeys. With stop_after_seen > 0 the walk (end to
  /// origin) stops after that many consecutive cells already marked free.
  void trace(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W, int stop_after_seen,
             ScanBricks& bricks, RayTraceStats& stats) const {
    if (stop_after_seen > 0)
      walk<true>(origin_W, end_W, stop_after_seen, bricks, stats);
    else
      walk<false>(origin_W, end_W, 0, bricks, stats);
  }

 private:
  template <bool kStopEarly>
  void walk(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W, int stop_after_seen,
            ScanBricks& bricks, RayTraceStats& stats) const;

  double resolution_m_;
  double inv_resolution_;
  int tree_max_val_;
};

template <bool kStopEarly>
void RayTracer::walk(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W,
                     int stop_after_seen, ScanBricks& bricks, RayTraceStats& stats) const {
  // Cell indices relative to the key offset (OcTree::coordToKey = floor(x/res) + max_val).
  int cur[3], goal[3];
  const Eigen::Vector3d dir = origin_W - end_W;  // walk end -> origin
  const double len = dir.norm();
  for (int i = 0; i < 3; ++i) {
    cur[i] = static_cast<int>(std::floor(end_W[i] * inv_resolution_));
    goal[i] = static_cast<int>(std::floor(origin_W[i] * inv_resolution_));
  }
  if (cur[0] == goal[0] && cur[1] == goal[1] && cur[2] == goal[2]) return;  // same cell
  if (len <= 0.0) return;
  auto mortonOf = [this](const int c[3]) {
    return map_core::mortonCode(octomap::OcTreeKey(static_cast<octomap::key_type>(c[0] + tree_max_val_),
                                         static_cast<octomap::key_type>(c[1] + tree_max_val_),
                                         static_cast<octomap::key_type>(c[2] + tree_max_val_)));
  };
  // Per axis: distance to the next border (t), between borders (dt), and the step
  // of the Morton code as a dilated integer (d = lowest bit of the axis mask for +1,
  // the whole mask for -1), added as ((code | ~M) + d) & M: the set bits of ~M carry
  // the sum over the other axes' bits. Scalars, not arrays, so that the loop runs in
  // registers.
  double t[3], dt[3];
  std::uint64_t dd[3];
  for (int i = 0; i < 3; ++i) {
    const std::uint64_t m = ScanBricks::kAxisMask[i];
    const double d = dir[i] / len;
    if (d > 0.0) {
      t[i] = ((cur[i] + 1) * resolution_m_ - end_W[i]) / d;
      dt[i] = resolution_m_ / d;
      dd[i] = m & (~m + 1u);  // lowest bit
    } else if (d < 0.0) {
      t[i] = (cur[i] * resolution_m_ - end_W[i]) / d;
      dt[i] = -resolution_m_ / d;
      dd[i] = m;
    } else {
      t[i] = dt[i] = std::numeric_limits<double>::infinity();
      dd[i] = 0u;
    }
  }
  double tx = t[0], ty = t[1], tz = t[2];
  const double dtx = dt[0], dty = dt[1], dtz = dt[2];
  const std::uint64_t ddx = dd[0], ddy = dd[1], ddz = dd[2];
  constexpr std::uint64_t kMx = ScanBricks::kAxisMask[0], kMy = ScanBricks::kAxisMask[1],
                          kMz = ScanBricks::kAxisMask[2];
  // Bound the walk: a ray crosses at most |d0|+|d1|+|d2| cell borders.
  const int budget = std::abs(goal[0] - cur[0]) + std::abs(goal[1] - cur[1]) +
                     std::abs(goal[2] - cur[2]) + 3;
  std::uint64_t code = mortonOf(cur);
  const std::uint64_t goal_code = mortonOf(goal);
  std::uint64_t* words = bricks.freeWords(ScanBricks::brickCode(code));
  int seen_run = 0;
  int n = 0;
  for (; n < budget; ++n) {
    // Nearest border first (ties go to the later axis). Plain branches: rays run
    // mostly along one axis, so the predictor gets most of them right, and this
    // measured faster than conditional moves or fixed-point masks here.
    std::uint64_t m, d;
    if (tx < ty) {
      if (tx < tz) {
        if (tx > len) break;  // next border lies beyond the origin (rounding)
        tx += dtx;
        m = kMx;
        d = ddx;
      } else {
        if (tz > len) break;
        tz += dtz;
        m = kMz;
        d = ddz;
      }
    } else if (ty < tz) {
      if (ty > len) break;
      ty += dty;
      m = kMy;
      d = ddy;
    } else {
      if (tz > len) break;
      tz += dtz;
      m = kMz;
      d = ddz;
    }
    const std::uint64_t next = (((code | ~m) + d) & m) | (code & ~m);
    if ((next ^ code) >> (3 * ScanBricks::kSideBits))  // left the brick
      words = bricks.freeWords(ScanBricks::brickCode(next));
    code = next;
    const std::uint32_t bit = ScanBricks::cellBit(code);
    std::uint64_t& w = words[bit >> 6];
    const std::uint64_t mask = 1ull << (bit & 63u);
    if constexpr (kStopEarly) {
      seen_run = (w & mask) ? seen_run + 1 : 0;
      w |= mask;
      if (seen_run >= stop_after_seen && code != goal_code) {
        ++stats.rays_stopped_early;
        stats.cells_visited += static_cast<std::uint64_t>(n + 1);
        return;
      }
    } else {
      w |= mask;
    }
    if (code == goal_code) {
      stats.cells_visited += static_cast<std::uint64_t>(n + 1);
      return;
    }
  }
  stats.cells_visited += static_cast<std::uint64_t>(n);
  const std::uint32_t gbit = ScanBricks::cellBit(goal_code);
  bricks.freeWords(ScanBricks::brickCode(goal_code))[gbit >> 6] |= 1ull << (gbit & 63u);
}

}  // namespace mcq::mapping
