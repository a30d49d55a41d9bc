#include "mapping/mapper.hpp"

#include <algorithm>
#include <cmath>

#include "map_core/keys.hpp"
#include "mapping/voxel_filter.hpp"

namespace mcq::mapping {

void MapperConfig::validate() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw ConfigError(std::string("mapping config: ") + what);
  };
  need(std::isfinite(resolution_m) && resolution_m > 0.0, "resolution_m must be > 0");
  need(std::isfinite(max_range_m) && max_range_m > 0.0, "max_range_m must be > 0");
  need(prob_hit > 0.5 && prob_hit < 1.0, "prob_hit must be in (0.5, 1)");
  need(prob_miss > 0.0 && prob_miss < 0.5, "prob_miss must be in (0, 0.5)");
  need(clamping_min > 0.0 && clamping_min < 0.5, "clamping_min must be in (0, 0.5)");
  need(clamping_max > 0.5 && clamping_max < 1.0, "clamping_max must be in (0.5, 1)");
  need(voxel_filter_size_m >= 0.0, "voxel_filter_size_m must be >= 0");
  need(ray_stop_after_seen >= 0, "ray_stop_after_seen must be >= 0");
  need(min_range_m >= 0.0 && min_range_m < max_range_m,
       "min_range_m must be in [0, max_range_m)");
}

Mapper::Mapper(const Config& config)
    : config_((config.validate(), config)),
      tracer_(config.resolution_m, 32768u) {
  tree_ = std::make_unique<MapTree>(config_.resolution_m, config_.reserve_nodes);
  tree_->setProbHit(config_.prob_hit);
  tree_->setProbMiss(config_.prob_miss);
  tree_->setClampingThresMin(config_.clamping_min);
  tree_->setClampingThresMax(config_.clamping_max);
  tree_->enableChangeDetection(config_.octomap_change_map);
}

Mapper::~Mapper() = default;

const octomap::OcTree& Mapper::tree() const { return tree_->octree(); }

const octomap::KeyBoolMap& Mapper::changedKeys() const { return tree_->octomapChangedKeys(); }

const std::vector<ChangedCell>& Mapper::changedCells() const { return tree_->changeLog(); }

void Mapper::resetChangeDetection() {
  ++change_epoch_;
  tree_->resetChangeDetection();
  tree_->clearChangeLog();
}

double Mapper::knownVolume_m3() const {
  const double r = config_.resolution_m;
  return static_cast<double>(known_cells_) * r * r * r;
}

bool Mapper::writeBinary(const std::string& path) const {
  // writeBinaryConst, not writeBinary: OctoMap's writeBinary first converts the
  // tree to maximum likelihood and prunes it, i.e. it changes the map being
  // flown. The flight process saves the map from its control thread, so that
  // change landed before or after a scan depending on thread timing and made
  // same-seed runs differ. The file holds the same occupancy.
  return tree_->writeBinaryConst(path);
}

std::size_t Mapper::restoreBinary(const std::string& path) {
  if (known_cells_ != 0) throw std::runtime_error("cannot restore the map " + path + ": the map is not empty");
  octomap::OcTree file_tree(config_.resolution_m);
  if (!file_tree.readBinary(path)) throw std::runtime_error("cannot read the map " + path + " (OctoMap binary)");
  if (std::abs(file_tree.getResolution() - config_.resolution_m) > 1e-9)
    throw std::runtime_error("the map " + path + " has resolution " + std::to_string(file_tree.getResolution()) +
                             " m, this flight maps at " + std::to_string(config_.resolution_m) + " m");
  std::vector<octomap::OcTreeKey> free_cells, occupied_cells;
  const unsigned depth = file_tree.getTreeDepth();
  for (auto it = file_tree.begin_leafs(), end = file_tree.end_leafs(); it != end; ++it) {
    auto& list = file_tree.isNodeOccupied(*it) ? occupied_cells : free_cells;
    // A pruned leaf stands for a cube of cells: each of them.
    const unsigned n = 1u << (depth - it.getDepth());
    const octomap::OcTreeKey corner = it.getIndexKey();
    for (unsigned x = 0; x < n; ++x)
      for (unsigned y = 0; y < n; ++y)
        for (unsigned z = 0; z < n; ++z)
          list.emplace_back(static_cast<octomap::key_type>(corner[0] + x), static_cast<octomap::key_type>(corner[1] + y),
                            static_cast<octomap::key_type>(corner[2] + z));
  }
  // One observation per pass, until every cell is at its bound (insertCells
  // drops the updates of clamped cells): 5 passes at the default model.
  const std::size_t total = free_cells.size() + occupied_cells.size();
  for (int pass = 0; pass < 256 && total > 0; ++pass)
    if (insertCells(free_cells, occupied_cells).clamped_skipped == total) break;
  return known_cells_;
}

InsertStats Mapper::insertCells(const std::vector<octomap::OcTreeKey>& free_cells,
                                const std::vector<octomap::OcTreeKey>& occupied_cells) {
  InsertStats stats;
  ++scan_count_;
  bricks_.clear();
  for (const auto& k : occupied_cells) stats.end_voxels += bricks_.setOccupied(k);
  for (const auto& k : free_cells) bricks_.setFree(k);
  stats.free_cells = bricks_.finalize();
  stats.clamped_skipped = tree_->dropClampedUpdates(bricks_);
  const MapTree::BatchStats b = tree_->applyBricks(bricks_);
  known_cells_ += b.leaves_created;
  stats.cells_created = b.leaves_created;
  stats.changed_cells = tree_->changeLog().size();
  return stats;
}

InsertStats Mapper::insertScan(const std::vector<Eigen::Vector3f>& points_W,
                               const Eigen::Vector3d& origin_W) {
  InsertStats stats;
  stats.points_in = points_W.size();
  ++scan_count_;

  const std::vector<Eigen::Vector3f>* points = &points_W;
  if (config_.voxel_filter_size_m > 0.0) {
    voxelFilter(points_W, static_cast<float>(config_.voxel_filter_size_m), filtered_);
    points = &filtered_;
  }

  const Eigen::Vector3f o = origin_W.cast<float>();
  const float max_r = static_cast<float>(config_.max_range_m);
  const float min_r = static_cast<float>(config_.min_range_m);

  // 1) Bin end points by map voxel: one ray per voxel instead of one per point.
  //    Hits go straight into the scan's bricks as occupied cells.
  bricks_.clear();
  maxrange_keys_.clear();
  ray_ends_.clear();
  truncated_.clear();
  for (const Eigen::Vector3f& p : *points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3f d = p - o;
    const float r = d.norm();
    if (r < min_r) continue;
    ++stats.points_used;
    octomap::OcTreeKey key;
    if (r <= max_r) {
      if (!tree_->coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), key)) continue;
      if (bricks_.setOccupied(key)) ray_ends_.push_back(p);
    } else {
      // Truncated ray: free space up to the range limit, no hit (as insertPointCloud).
      const Eigen::Vector3f e = o + d * (max_r / r);
      if (!tree_->coordToKeyChecked(octomap::point3d(e.x(), e.y(), e.z()), key)) continue;
      if (maxrange_keys_.insert(map_core::packKey(key))) truncated_.push_back(e);
    }
  }
  stats.end_voxels = ray_ends_.size();
  stats.maxrange_rays = truncated_.size();
  ray_ends_.insert(ray_ends_.end(), truncated_.begin(), truncated_.end());

  // 2) Free cells: the union of the rays' cells (end cell excluded, as computeRayKeys),
  //    traced from each end back towards the sensor into the bricks' free bitmaps.
  RayTraceStats trace_stats;
  for (const Eigen::Vector3f& e : ray_ends_) {
    tracer_.trace(origin_W, e.cast<double>(), config_.ray_stop_after_seen, bricks_, trace_stats);
  }
  stats.ray_cells_visited = trace_stats.cells_visited;

  // 3) Occupied wins over free; the bricks in Morton order are the depth-first order.
  stats.free_cells = bricks_.finalize();

  // 4) One descent for the whole scan, without the updates that would not change
  //    a cell (clamped; in a map of earlier scans most of them).
  stats.clamped_skipped = tree_->dropClampedUpdates(bricks_);
  const MapTree::BatchStats b = tree_->applyBricks(bricks_);
  known_cells_ += b.leaves_created;
  stats.cells_created = b.leaves_created;
  stats.changed_cells = tree_->changeLog().size();
  return stats;
}

}  // namespace mcq::mapping
