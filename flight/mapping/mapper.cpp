#include "mapping/mapper.hpp"

#include <algorithm>
#include <cmath>

#include "mapping/key_utils.hpp"
#include "mapping/radix_sort.hpp"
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
  tree_ = std::make_unique<MapTree>(config_.resolution_m);
  tree_->setProbHit(config_.prob_hit);
  tree_->setProbMiss(config_.prob_miss);
  tree_->setClampingThresMin(config_.clamping_min);
  tree_->setClampingThresMax(config_.clamping_max);
  tree_->enableChangeDetection(config_.octomap_change_map);
}

Mapper::~Mapper() = default;

const octomap::OcTree& Mapper::tree() const { return *tree_; }

const octomap::KeyBoolMap& Mapper::changedKeys() const {
  // OcTree exposes only iterators; the map itself is what the explorer walks.
  struct Access : MapTree {
    static const octomap::KeyBoolMap& of(const MapTree& t) {
      return static_cast<const Access&>(t).changed_keys;
    }
  };
  return Access::of(*tree_);
}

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
  // same-seed runs differ (issue 2). The file holds the same occupancy.
  return tree_->writeBinaryConst(path);
}

InsertStats Mapper::insertCells(const std::vector<octomap::OcTreeKey>& free_cells,
                                const std::vector<octomap::OcTreeKey>& occupied_cells) {
  InsertStats stats;
  ++scan_count_;
  end_keys_.clear();
  for (const auto& k : occupied_cells) end_keys_.insert(packKey(k));
  maxrange_keys_.clear();  // reused as the set of free cells
  for (const auto& k : free_cells) maxrange_keys_.insert(packKey(k));
  codes_.clear();
  for (std::uint64_t pk : maxrange_keys_.keys())
    if (!end_keys_.contains(pk)) codes_.push_back(mortonFromPacked(pk));
  stats.free_cells = codes_.size();
  for (std::uint64_t pk : end_keys_.keys()) codes_.push_back(mortonFromPacked(pk) | kOccupiedBit);
  stats.end_voxels = end_keys_.size();
  radixSort48(codes_, sort_scratch_);
  const MapTree::BatchStats b = tree_->applySortedUpdates(codes_);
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
  const octomap::point3d origin(o.x(), o.y(), o.z());
  const float max_r = static_cast<float>(config_.max_range_m);
  const float min_r = static_cast<float>(config_.min_range_m);

  // 1) Bin end points by map voxel: one ray per voxel instead of one per point.
  end_keys_.clear();
  maxrange_keys_.clear();
  ray_ends_.clear();
  std::size_t num_hit_rays = 0;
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
      if (end_keys_.insert(packKey(key))) ray_ends_.push_back(p);
    } else {
      // Truncated ray: free space up to the range limit, no hit (as insertPointCloud).
      const Eigen::Vector3f e = o + d * (max_r / r);
      if (!tree_->coordToKeyChecked(octomap::point3d(e.x(), e.y(), e.z()), key)) continue;
      if (maxrange_keys_.insert(packKey(key))) truncated_.push_back(e);
    }
  }
  num_hit_rays = ray_ends_.size();
  ray_ends_.insert(ray_ends_.end(), truncated_.begin(), truncated_.end());
  stats.end_voxels = num_hit_rays;
  stats.maxrange_rays = truncated_.size();

  // 2) Free cells: the union of the rays' cells (end cell excluded, as computeRayKeys),
  //    traced from each end back towards the sensor.
  // The rays stay inside the box spanned by the sensor and the ray ends.
  {
    std::uint32_t lo[3], hi[3];
    const octomap::OcTreeKey ko = tree_->coordToKey(origin);
    for (int i = 0; i < 3; ++i) lo[i] = hi[i] = ko[i];
    for (const Eigen::Vector3f& e : ray_ends_) {
      const octomap::OcTreeKey k = tree_->coordToKey(octomap::point3d(e.x(), e.y(), e.z()));
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min<std::uint32_t>(lo[i], k[i]);
        hi[i] = std::max<std::uint32_t>(hi[i], k[i]);
      }
    }
    for (int i = 0; i < 3; ++i) {  // one cell of slack for rounding at the borders
      lo[i] = lo[i] > 0 ? lo[i] - 1 : 0;
      hi[i] = hi[i] < 65535 ? hi[i] + 1 : 65535;
    }
    free_keys_.reset(lo, hi, config_.max_bitmap_cells);
  }
  // End voxels go in first: rays walking through them add nothing (occupied wins).
  for (std::uint64_t pk : end_keys_.keys()) free_keys_.insert(pk);
  const std::size_t num_end = free_keys_.size();
  RayTraceStats trace_stats;
  for (const Eigen::Vector3f& e : ray_ends_) {
    tracer_.trace(origin_W, e.cast<double>(), config_.ray_stop_after_seen, free_keys_,
                  trace_stats);
  }
  stats.ray_cells_visited = trace_stats.cells_visited;

  // 3) One update per cell, occupied preferred over free, in depth-first order.
  codes_.clear();
  codes_.reserve(free_keys_.size() + end_keys_.size());
  const std::vector<std::uint64_t>& cells = free_keys_.keys();
  for (std::size_t i = num_end; i < cells.size(); ++i) codes_.push_back(mortonFromPacked(cells[i]));
  stats.free_cells = codes_.size();
  for (std::uint64_t pk : end_keys_.keys()) codes_.push_back(mortonFromPacked(pk) | kOccupiedBit);
  radixSort48(codes_, sort_scratch_);

  const MapTree::BatchStats b = tree_->applySortedUpdates(codes_);
  known_cells_ += b.leaves_created;
  stats.cells_created = b.leaves_created;
  stats.changed_cells = tree_->changeLog().size();
  return stats;
}

}  // namespace mcq::mapping
