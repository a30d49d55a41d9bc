#pragma once
// Incremental frontier exploration (paper Sec. "Incremental Frontiers Based
// Exploration"): frontier detection on changed cells (Alg. 1), a global store of
// clustered frontiers, classification into directly (D) and indirectly (I)
// accessible sets (Alg. 2) and selection (least alpha in D, else least Eq. 3 cost
// in I: a global re-position). Pure: time is an argument, no clock is read.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "explorer/cell_state.hpp"
#include "explorer/config_error.hpp"
#include "explorer/frontier_detector.hpp"
#include "explorer/frontier_store.hpp"
#include "explorer/segment_check.hpp"
#include "map_core/key_set.hpp"
#include "mapping/mapper.hpp"

namespace mcq::explorer {

struct ExplorerConfig {
  FrontierDetectorConfig detector;  ///< n, neighbourhood, r (Alg. 1)
  double cluster_size_m = 2.0;      ///< edge of the clustering cube
  std::size_t min_cluster_cells = 1;  ///< smaller clusters are not goals
  double fov_theta_rad = 1.5707963267948966;  ///< theta: horizontal FOV of D (90 deg)
  double max_height_diff_m = 1.5;   ///< h_r (Alg. 2)
  double max_direct_distance_m = 0.0;  ///< D only within this range; 0 = no limit
  SegmentCheckConfig segment;       ///< straight, collision-free segment test for D
  double w_alpha = 1.0;             ///< W_alpha of Eq. 3 (per rad)
  double w_height = 1.0;            ///< W_h of Eq. 3 (per m)
  double w_distance = 0.1;          ///< W_d of Eq. 3 (per m)
  /// Changed cells in an inaccessible cluster's cube that make it eligible again.
  int unmark_after_changes = 10;
  /// A view point needs this clearance from occupied cells (view_point.hpp):
  /// it is moved up to view_point_max_shift_m away from the walls to get it.
  /// 0 = off; the exploration pipeline sets the planner's vehicle radius.
  double view_point_clearance_m = 0.0;
  double view_point_max_shift_m = 1.0;
  /// Throws ConfigError naming the first invalid field.
  void validate() const;
};

enum class GoalKind { None, Direct, Reposition };

struct ClassifiedCluster {
  FrontierCluster cluster;
  bool direct = false;  ///< in D (else in I)
  double alpha_rad = 0.0;
  double height_diff_m = 0.0;  ///< view point z - vehicle z
  double distance_m = 0.0;
  double cost = 0.0;           ///< Eq. 3 (computed for every cluster)
};

struct ExplorationResult {
  GoalKind kind = GoalKind::None;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  ///< view point of the chosen cluster
  ClusterId cluster_id = 0;
  double alpha_rad = 0.0;  ///< of the goal
  double cost = 0.0;       ///< Eq. 3 of the goal
  std::size_t num_direct = 0;      ///< |D|
  std::size_t num_indirect = 0;    ///< |I|
  std::size_t num_clusters = 0;    ///< all stored clusters
  std::size_t num_inaccessible = 0;
  std::size_t num_above_ceiling = 0;  ///< clusters not goals: view point above the goal ceiling
  std::size_t num_frontier_cells = 0;
  std::size_t changed_cells = 0;     ///< changed map cells processed this update
  std::size_t cells_examined = 0;    ///< Alg. 1 tests run (changed cells + neighbours)
  std::size_t frontiers_added = 0;
  std::size_t frontiers_removed = 0;
  double t_s = 0.0;
};

class Explorer {
 public:
  using Config = ExplorerConfig;

  explicit Explorer(const Config& config = Config{});

  /// p_W: vehicle position; v_fwd_W: direction of travel (paper Eq. 2, normalised
  /// displacement; zero = unknown, then every cluster has alpha 0). Examines the
  /// mapper's changed cells once per scan. Call mapper.resetChangeDetection() after
  /// each update; without it only newly appended log entries are processed, and a
  /// cell that flips again before a reset is not listed again by the mapper.
  ExplorationResult update(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                           const Eigen::Vector3d& v_fwd_W, double t_s);

  /// The two halves of update(), for callers (and benchmarks) that need them apart.
  /// updateFrontiers: Alg. 1 on the mapper's changed cells, the store, the known
  /// sphere and the clusters' view points; cost follows the changed cells.
  void updateFrontiers(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                       ExplorationResult& r);
  /// classifyAndSelect: Alg. 2 and the selection over the stored clusters; cost
  /// follows the number of clusters (and the segment checks of those in view).
  void classifyAndSelect(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                         const Eigen::Vector3d& v_fwd_W, ExplorationResult& r);

  /// The planner cannot reach this cluster: it is not chosen again until the map
  /// in its cube changes (Config::unmark_after_changes cells). False if unknown id.
  bool markInaccessible(ClusterId id);
  /// Same for the cluster whose view point is nearest p_W (within cluster_size_m).
  bool markInaccessible(const Eigen::Vector3d& p_W);

  /// Clusters whose view point is above z_m are neither in D nor in I from the
  /// next classification on (+inf, the default: no ceiling). The flight's
  /// strategy sets it from the top of the known map (the open sky above a
  /// skylight shaft; incremental_frontier_strategy.hpp).
  void setGoalCeiling(double z_m) { goal_ceiling_m_ = z_m; }
  double goalCeiling() const { return goal_ceiling_m_; }

  /// D and I of the last update, in cluster-id order.
  const std::vector<ClassifiedCluster>& classified() const { return classified_; }
  const FrontierStore& store() const { return store_; }
  const Config& config() const { return config_; }

 private:
  void processChanges(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                      ExplorationResult& r);

  Config config_;
  FrontierStore store_;
  std::vector<int> nb_index_;  // the neighbourhood's cells (index into a 3x3x3 read)
  std::unique_ptr<CellStateReader> reader_;
  const octomap::OcTree* reader_tree_ = nullptr;
  const mapping::Mapper* last_mapper_ = nullptr;
  std::uint64_t last_scan_count_ = ~0ull;
  std::uint64_t last_epoch_ = ~0ull;
  std::size_t last_log_size_ = 0;
  map_core::KeySet candidates_;
  struct Deferred {
    octomap::OcTreeKey key;
    bool frontier;
    int unknown;
  };
  std::vector<Deferred> deferred_;
  std::vector<ClassifiedCluster> classified_;
  double goal_ceiling_m_ = std::numeric_limits<double>::infinity();
};

}  // namespace mcq::explorer
