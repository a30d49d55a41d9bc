#include "explorer/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace mcq::explorer {

using map_core::packKey;
using map_core::unpackKey;

void ExplorerConfig::validate() const {
  detector.validate();
  auto need = [](bool ok, const char* what) {
    if (!ok) throw ConfigError(std::string("explorer config: ") + what);
  };
  need(cluster_size_m > 0.0, "cluster_size_m must be > 0");
  need(fov_theta_rad > 0.0 && fov_theta_rad <= 2.0 * M_PI, "fov_theta_rad must be in (0, 2 pi]");
  need(max_height_diff_m >= 0.0, "max_height_diff_m must be >= 0");
  need(max_direct_distance_m >= 0.0, "max_direct_distance_m must be >= 0");
  need(segment.vehicle_radius_m >= 0.0, "segment.vehicle_radius_m must be >= 0");
  need(w_alpha >= 0.0 && w_height >= 0.0 && w_distance >= 0.0,
       "w_alpha, w_height, w_distance must be >= 0");
  need(unmark_after_changes >= 1, "unmark_after_changes must be >= 1");
  need(view_point_clearance_m >= 0.0, "view_point_clearance_m must be >= 0");
  need(view_point_max_shift_m >= 0.0, "view_point_max_shift_m must be >= 0");
}

Explorer::Explorer(const Config& config)
    : config_((config.validate(), config)),
      store_(config.cluster_size_m, config.unmark_after_changes, config.view_point_clearance_m,
             config.view_point_max_shift_m),
      nb_index_(neighbourIndices(config.detector.use_26_neighbourhood)) {}

void Explorer::processChanges(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                              ExplorationResult& r) {
  CellStateReader& reader = *reader_;
  const auto& log = mapper.changedCells();
  // If the mapper was not reset since the last update, its log still holds the
  // entries already processed: take only the ones appended since.
  const std::size_t first =
      (last_mapper_ == &mapper && last_epoch_ == mapper.changeEpoch()) ? last_log_size_ : 0;
  last_epoch_ = mapper.changeEpoch();
  last_log_size_ = log.size();
  struct Range {
    const mapping::ChangedCell* b;
    const mapping::ChangedCell* e;
    const mapping::ChangedCell* begin() const { return b; }
    const mapping::ChangedCell* end() const { return e; }
  } changes{log.data() + std::min(first, log.size()), log.data() + log.size()};
  r.changed_cells = static_cast<std::size_t>(changes.e - changes.b);
  // Bring the reader's cached blocks up to date before any read.
  reader.patch(changes.begin(), changes.end(),
               [](const mapping::ChangedCell& c) -> const octomap::OcTreeKey& { return c.key; },
               [](const mapping::ChangedCell& c) { return c.occupied; });
  const int n = config_.detector.min_unknown_neighbours;
  // Alg. 1 examines only the changed cells. A change also affects the frontier
  // status of its neighbours; for stored frontiers that is bookkept without
  // reading the map: each stored cell keeps its count of unknown neighbours.
  // Pass 1 -- effects on cells stored before this update:
  //   newly known free neighbour     -> count - 1, removed when below n;
  //   newly known / flipped occupied -> removed (Alg. 1: an occupied neighbour);
  //   a stored cell that changed     -> removed here, re-examined in pass 2.
  // An occupied cell turned free can make its neighbours frontiers: those are
  // re-examined in pass 2 in full (rare: flips are few).
  candidates_.clear();
  deferred_.clear();
  const double r2 = config_.detector.known_radius_m * config_.detector.known_radius_m;
  CellState nb[27];
  std::int8_t* stored[27];
  for (const mapping::ChangedCell& c : changes) {
    const Eigen::Vector3d p = store_.centreOf(c.key);
    store_.noteMapChange(p);
    const CellState s = reader.state(c.key);
    if (!c.newly_known) r.frontiers_removed += store_.remove(c.key) ? 1 : 0;
    const bool freed = !c.newly_known && s == CellState::Free;
    // Which neighbours are stored frontiers: usually none, then pass 1 has
    // nothing to bookkeep for this cell.
    const bool any_stored = !freed && store_.storedNeighbourhood(c.key, stored);
    // Alg. 1 on the cell itself: free and outside the known sphere r.
    const bool test_self = s == CellState::Free && (p - p_W).squaredNorm() >= r2;
    // One neighbourhood read serves pass 1 and the cell's own test; an occupied
    // cell with no stored frontier around it needs none.
    if (freed || any_stored || test_self) reader.neighbourhood(c.key, nb);
    if (freed) {
      for (const int i : nb_index_) {
        // Only free cells can be frontiers.
        if (nb[i] != CellState::Free) continue;
        octomap::OcTreeKey nk;
        if (neighbourKey(c.key, i, nk)) candidates_.insert(packKey(nk));
      }
    } else if (any_stored) {
      for (const int i : nb_index_) {
        if (stored[i] == nullptr || nb[i] != CellState::Free) continue;
        // Removing a cell leaves the other pointers valid (only add() moves them).
        if (s == CellState::Occupied || --*stored[i] < n) {
          octomap::OcTreeKey nk;
          if (neighbourKey(c.key, i, nk)) r.frontiers_removed += store_.remove(nk) ? 1 : 0;
        }
      }
    }
    if (s != CellState::Free) continue;
    ++r.cells_examined;
    int unknown = 0;
    const bool is_frontier =
        test_self && frontierFromNeighbourhood(nb, config_.detector, nb_index_, &unknown);
    deferred_.push_back(Deferred{c.key, is_frontier, unknown});
  }
  store_.flushMapChanges();
  // Pass 2 -- apply the changed free cells' own results (after all of pass 1, so
  // their fresh counts are not decremented again), then the full Alg. 1 test of
  // the neighbours of freed cells.
  for (const Deferred& d : deferred_) {
    if (d.frontier) {
      r.frontiers_added += store_.add(d.key, d.unknown) ? 1 : 0;
    } else {
      r.frontiers_removed += store_.remove(d.key) ? 1 : 0;
    }
  }
  r.cells_examined += candidates_.size();
  int unknown = 0;
  for (std::uint64_t pk : candidates_.keys()) {
    const octomap::OcTreeKey k = unpackKey(pk);
    if (isFrontierCell(reader, k, p_W, config_.detector, nb_index_, &unknown)) {
      r.frontiers_added += store_.add(k, unknown) ? 1 : 0;
    } else {
      r.frontiers_removed += store_.remove(k) ? 1 : 0;
    }
  }
}

ExplorationResult Explorer::update(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                                   const Eigen::Vector3d& v_fwd_W, double t_s) {
  ExplorationResult r;
  r.t_s = t_s;
  updateFrontiers(mapper, p_W, r);
  classifyAndSelect(mapper, p_W, v_fwd_W, r);
  return r;
}

void Explorer::updateFrontiers(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                               ExplorationResult& r) {
  const octomap::OcTree& tree = mapper.tree();
  if (!reader_ || reader_tree_ != &tree) {
    reader_ = std::make_unique<CellStateReader>(tree);
    reader_tree_ = &tree;
  }
  store_.setResolution(tree.getResolution());
  // Each scan's changes are examined once (update may be called more often).
  if (last_mapper_ != &mapper || last_scan_count_ != mapper.scanCount()) {
    // The reader's cached blocks stay valid if every cell changed since the last
    // update is in the log processChanges() reads (it patches them): exactly one
    // insertion since then, after exactly one reset (the log is not empty, so the
    // reset came first). Without a reset a cell that flipped back is not listed
    // again; anything else (a skipped scan, another mapper): re-read the tree.
    const bool complete = last_mapper_ == &mapper &&
                          mapper.scanCount() == last_scan_count_ + 1 &&
                          mapper.changeEpoch() == last_epoch_ + 1 &&
                          !mapper.changedCells().empty();
    if (!complete) reader_->invalidate();
    processChanges(mapper, p_W, r);
    last_mapper_ = &mapper;
    last_scan_count_ = mapper.scanCount();
  }
  // Alg. 1: the sphere of radius r around the vehicle is known space.
  r.frontiers_removed += store_.removeWithin(p_W, config_.detector.known_radius_m);
  store_.refresh(*reader_);
  r.num_clusters = store_.numClusters();
  r.num_frontier_cells = store_.numCells();
}

void Explorer::classifyAndSelect(const mapping::Mapper& mapper, const Eigen::Vector3d& p_W,
                                 const Eigen::Vector3d& v_fwd_W, ExplorationResult& r) {
  if (!reader_ || reader_tree_ != &mapper.tree()) {
    reader_ = std::make_unique<CellStateReader>(mapper.tree());
    reader_tree_ = &mapper.tree();
  }
  // Alg. 2: classify the clusters into D (alpha <= theta/2, |dH| <= h_r) and I.
  // The straight-segment test is the text's "directly accessible" (Sec. 6, beside
  // Alg. 2), not a line of Alg. 2.
  classified_.clear();
  // A classification again after a mark (or a new ceiling) that leaves no
  // cluster chooses none, not the one chosen before.
  r.kind = GoalKind::None;
  const double v_norm = v_fwd_W.norm();
  const double half_fov = 0.5 * config_.fov_theta_rad;
  const ClassifiedCluster* best_d = nullptr;
  const ClassifiedCluster* best_i = nullptr;
  for (const FrontierCluster& c : store_.clusters()) {
    if (c.inaccessible) {
      ++r.num_inaccessible;
      continue;
    }
    if (c.num_cells < config_.min_cluster_cells) continue;
    if (c.view_point_W.z() > goal_ceiling_m_) {
      ++r.num_above_ceiling;
      continue;
    }
    ClassifiedCluster cc;
    cc.cluster = c;
    const Eigen::Vector3d f = c.view_point_W - p_W;  // frontier vector
    cc.distance_m = f.norm();
    cc.height_diff_m = f.z();
    if (v_norm > 1e-9 && cc.distance_m > 1e-9) {
      // alpha_i = acos(p_f . V_fwd / (|p_f| |V_fwd|)) (paper Sec. 6, unnumbered, after Eq. 2)
      const double cosa = f.dot(v_fwd_W) / (cc.distance_m * v_norm);
      cc.alpha_rad = std::acos(std::clamp(cosa, -1.0, 1.0));
    }
    // Eq. 3, |sum(W_alpha alpha_i, W_h dH_i, W_d d_i)| in the paper, read as the sum
    // of the three weighted terms of one frontier: C = W_alpha alpha + W_h |dH| + W_d d
    cc.cost = config_.w_alpha * cc.alpha_rad + config_.w_height * std::abs(cc.height_diff_m) +
              config_.w_distance * cc.distance_m;
    cc.direct = cc.alpha_rad <= half_fov &&
                std::abs(cc.height_diff_m) <= config_.max_height_diff_m &&
                (config_.max_direct_distance_m <= 0.0 ||
                 cc.distance_m <= config_.max_direct_distance_m) &&
                segmentClear(*reader_, p_W, c.view_point_W, config_.segment);
    classified_.push_back(cc);
  }
  for (const ClassifiedCluster& cc : classified_) {
    if (cc.direct) {
      ++r.num_direct;
      if (!best_d || cc.alpha_rad < best_d->alpha_rad ||
          (cc.alpha_rad == best_d->alpha_rad && cc.distance_m < best_d->distance_m))
        best_d = &cc;
    } else {
      ++r.num_indirect;
      if (!best_i || cc.cost < best_i->cost) best_i = &cc;
    }
  }
  const ClassifiedCluster* goal = best_d ? best_d : best_i;
  if (goal) {
    r.kind = best_d ? GoalKind::Direct : GoalKind::Reposition;
    r.goal_W = goal->cluster.view_point_W;
    r.cluster_id = goal->cluster.id;
    r.alpha_rad = goal->alpha_rad;
    r.cost = goal->cost;
  }
}

bool Explorer::markInaccessible(ClusterId id) { return store_.markInaccessible(id); }

bool Explorer::markInaccessible(const Eigen::Vector3d& p_W) {
  double best = config_.cluster_size_m;
  ClusterId id = 0;
  bool found = false;
  for (const FrontierCluster& c : store_.clusters()) {
    const double d = (c.view_point_W - p_W).norm();
    if (d <= best) {
      best = d;
      id = c.id;
      found = true;
    }
  }
  if (!found) id = store_.clusterIdOf(p_W);
  return store_.markInaccessible(id);
}

}  // namespace mcq::explorer
