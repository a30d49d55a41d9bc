#pragma once
// Occupancy mapping of lidar scans into an OctoMap OcTree, fast enough for a
// VLP-16 scan every 100 ms (see docs/mapping.md for the method and the figures).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "map_core/key_set.hpp"
#include "mapping/map_tree.hpp"
#include "mapping/ray_tracer.hpp"
#include "mapping/scan_bricks.hpp"

namespace mcq::mapping {

/// Thrown for an invalid Mapper::Config; what() names the field.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MapperConfig {
  double resolution_m = 0.2;
  /// Sensor range R: longer rays are truncated here and only clear free space.
  double max_range_m = 30.0;
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamping_min = 0.1192;
  double clamping_max = 0.971;
  /// PCL voxel-grid leaf size applied to the end points first; 0 disables it.
  /// End points are always de-duplicated by map voxel, which is exact at the map
  /// resolution; a coarser filter trades map detail for speed.
  double voxel_filter_size_m = 0.0;
  /// A ray (walked from its end back to the sensor) stops after this many
  /// consecutive cells already cleared by this scan's earlier rays; 0 walks every
  /// ray to the sensor (exactly insertPointCloud's free cells for the binned rays).
  int ray_stop_after_seen = 0;
  /// Also fill OctoMap's change map (enableChangeDetection); costs ~0.1 us per
  /// changed cell (a node-based hash map), so it is off unless a user needs it.
  bool octomap_change_map = false;
  /// Points closer than this to the origin (the vehicle itself) are ignored.
  double min_range_m = 0.0;
  /// Octree nodes allocated and faulted in at construction (16 bytes each, plus
  /// child arrays of 64 bytes for a quarter as many, and as many change-log entries
  /// of 8 bytes: 20 MB at the default), so that the first scans, which create
  /// ~200-300k nodes, do not pay page faults; beyond the reserve the tree grows in
  /// blocks of 16k nodes. 0 reserves nothing.
  std::size_t reserve_nodes = std::size_t{1} << 19;

  /// Throws ConfigError naming the first invalid field.
  void validate() const;
};

struct InsertStats {
  std::size_t points_in = 0;        ///< points given
  std::size_t points_used = 0;      ///< after the optional voxel filter and range gate
  std::size_t end_voxels = 0;       ///< unique occupied end voxels (hits within range)
  std::size_t maxrange_rays = 0;    ///< unique truncated rays (free only)
  std::size_t free_cells = 0;       ///< unique cells observed free
  std::size_t clamped_skipped = 0;  ///< updates on clamped cells, dropped (no change)
  std::size_t ray_cells_visited = 0;  ///< cells walked by the ray tracer
  std::size_t cells_created = 0;    ///< newly known leaf cells
  std::size_t changed_cells = 0;    ///< changed keys accumulated since the last reset
};

class Mapper {
 public:
  using Config = MapperConfig;

  explicit Mapper(const Config& config = Config{});
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  /// Integrates one scan (points and origin in the world frame). Each cell is
  /// updated once per scan: occupied for the voxels holding in-range end points,
  /// free along one ray per unique end voxel (hits) or per unique truncated end
  /// point (rays longer than max_range_m), occupied winning over free.
  InsertStats insertScan(const std::vector<Eigen::Vector3f>& points_W,
                         const Eigen::Vector3d& origin_W);

  /// Integrates single observations of given cells (free misses, occupied hits),
  /// each once, through the same path as insertScan (change log included). For
  /// hand-built maps in tests and tools; a cell listed in both counts as occupied.
  InsertStats insertCells(const std::vector<octomap::OcTreeKey>& free_cells,
                          const std::vector<octomap::OcTreeKey>& occupied_cells);

  const octomap::OcTree& tree() const;
  const Config& config() const { return config_; }

  /// Cells that changed since the last resetChangeDetection(), each once:
  /// newly known cells and cells whose occupancy flipped. This is what the
  /// frontier detector examines instead of the whole map.
  const std::vector<ChangedCell>& changedCells() const;
  /// OctoMap's own change map (tree().changedKeysBegin()), filled only when
  /// Config::octomap_change_map is set: value true = new cell, false = flipped.
  const octomap::KeyBoolMap& changedKeys() const;
  void resetChangeDetection();
  /// Number of resetChangeDetection() calls: a consumer that saw the change log at
  /// the same epoch only needs the entries appended since.
  std::uint64_t changeEpoch() const { return change_epoch_; }
  /// Number of insertScan() / insertCells() calls so far.
  std::uint64_t scanCount() const { return scan_count_; }

  /// Explored volume: every known (free or occupied) cell, kept incrementally.
  double knownVolume_m3() const;
  std::size_t knownCellCount() const { return known_cells_; }

  /// Writes the tree as an OctoMap binary (.bt) file; false on I/O failure.
  /// Leaves the tree untouched (no maximum-likelihood conversion, no pruning).
  bool writeBinary(const std::string& path) const;

  /// Puts a map written by writeBinary back into this one, which must be
  /// empty (a restarted flight rebuilds its map from its checkpoint). A .bt
  /// file holds each known cell's maximum-likelihood state, free or
  /// occupied, not its log-odds: each cell is observed that way until it
  /// reaches its clamping bound (a well-observed cell; later scans move it
  /// as they would any such cell). The cells come out as newly known in
  /// changedCells(), so the explorer and the planners take in the whole map
  /// at the next scan. Returns the number of known cells; throws
  /// std::runtime_error naming the file (unreadable, another resolution,
  /// this map not empty).
  std::size_t restoreBinary(const std::string& path);

 private:
  Config config_;
  std::unique_ptr<MapTree> tree_;
  std::size_t known_cells_ = 0;
  std::uint64_t scan_count_ = 0;
  std::uint64_t change_epoch_ = 0;
  // Scratch reused across scans so the steady state does not allocate.
  ScanBricks bricks_;         // this scan's free and occupied cells
  map_core::KeySet maxrange_keys_;  // distinct end voxels of truncated rays
  std::vector<Eigen::Vector3f> ray_ends_;
  std::vector<Eigen::Vector3f> truncated_;
  std::vector<Eigen::Vector3f> filtered_;
  RayTracer tracer_;
};

}  // namespace mcq::mapping
