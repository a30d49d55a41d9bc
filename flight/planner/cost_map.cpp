#include "planner/cost_map.hpp"

#include <algorithm>
#include <cmath>

#include <octomap/OcTree.h>

namespace mcq::planner {
namespace {
constexpr float kUncached = -1.0f;  // a cell cost is >= 1 or inf

std::string num(double v) { return std::to_string(v); }
}  // namespace

void CostConfig::validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw PlannerConfigError("planner.resolution_m must be > 0, got " + num(resolution_m));
  if (!(cost_unknown >= 1.0) || !std::isfinite(cost_unknown))
    throw PlannerConfigError("planner.cost_unknown (C_u) must be >= 1, got " + num(cost_unknown));
  if (!(cost_occupied >= cost_unknown) || !std::isfinite(cost_occupied))
    throw PlannerConfigError("planner.cost_occupied (C_o) must be finite and >= C_u, got " +
                             num(cost_occupied));
  if (risk_radius_vox < 0 || risk_radius_vox > 30)
    throw PlannerConfigError("planner.risk_radius_vox must be in [0, 30], got " +
                             std::to_string(risk_radius_vox));
  if (!(vehicle_radius_m >= 0.0) || vehicle_radius_m > 30.0 * resolution_m)
    throw PlannerConfigError("planner.vehicle_radius_m must be in [0, 30 cells], got " +
                             num(vehicle_radius_m));
  if (!(bound_margin_m >= 0.0) || !std::isfinite(bound_margin_m))
    throw PlannerConfigError("planner.bound_margin_m must be >= 0, got " + num(bound_margin_m));
  if (cost_cache_blocks < 1 || cost_cache_blocks > (1 << 20) ||
      (cost_cache_blocks & (cost_cache_blocks - 1)) != 0)
    throw PlannerConfigError("planner.cost_cache_blocks must be a power of two in [1, 2^20], got " +
                             std::to_string(cost_cache_blocks));
}

CostMap::CostMap(const CostConfig& config) : config_(config), stamp_(256), processed_(256) {
  config_.validate();
  static const double kLen[4] = {0.0, 1.0, std::sqrt(2.0), std::sqrt(3.0)};
  for (int i = 0; i < 4; ++i) half_len_[i] = 0.5 * config_.resolution_m * kLen[i];
  // A cell is blocked when its centre is closer than vehicle_radius + half a
  // cell to an occupied cell centre, i.e. its clearance to the wall surface
  // (half a cell nearer than the wall cell's centre) is below the vehicle
  // radius. A passage of free width w is then passable iff w >= 2 radius.
  if (config_.vehicle_radius_m > 0.0) {
    const double r_cells = config_.vehicle_radius_m / config_.resolution_m + 0.5;
    blocked_dist_sq_ = static_cast<int>(std::ceil(r_cells * r_cells - 1e-9));
  }
  const int risk_sq = config_.risk_radius_vox * config_.risk_radius_vox;
  layer_radius_sq_ = std::max({risk_sq, blocked_dist_sq_, 1});
  const int n = static_cast<int>(std::ceil(std::sqrt(layer_radius_sq_)));
  for (int dx = -n; dx <= n; ++dx)
    for (int dy = -n; dy <= n; ++dy)
      for (int dz = -n; dz <= n; ++dz) {
        const int d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < layer_radius_sq_) offsets_.push_back({{dx, dy, dz}, d2});
      }
  offsets_xyz_ = offsets_;  // generated in x, y, z order
  risk_by_d2_.assign(static_cast<std::size_t>(layer_radius_sq_), 0.0);
  for (int d2 = 0; d2 < risk_sq && d2 < layer_radius_sq_; ++d2)
    risk_by_d2_[static_cast<std::size_t>(d2)] = config_.cost_unknown / (std::sqrt(double(d2)) + 1.0);
  std::stable_sort(offsets_.begin(), offsets_.end(),
                   [](const Offset& a, const Offset& b) { return a.dist_sq < b.dist_sq; });
  first_at_d2_.assign(static_cast<std::size_t>(layer_radius_sq_) + 1, offsets_.size());
  for (std::size_t i = offsets_.size(); i-- > 0;)
    for (int d2 = offsets_[i].dist_sq; d2 >= 0 && first_at_d2_[static_cast<std::size_t>(d2)] > i; --d2)
      first_at_d2_[static_cast<std::size_t>(d2)] = i;
}

namespace {
using map_core::blockKey;  // floor division of the cell index by 8
inline std::size_t localIndex(const CellIndex& c) { return map_core::indexInBlock(c); }
}  // namespace

std::uint16_t* CostMap::distSlot(const CellIndex& c, bool create) {
  const std::uint64_t bk = blockKey(c);
  if (!create) {
    const std::uint32_t* bi = block_of_.find(bk);
    return bi != nullptr ? &blocks_[*bi][localIndex(c)] : nullptr;
  }
  bool added = false;
  const std::uint32_t bi = block_of_.insert(bk, added);
  if (added) {  // the next slot: blocks are never erased
    blocks_.emplace_back();
    blocks_.back().fill(kNoDist);
  }
  return &blocks_[bi][localIndex(c)];
}

bool CostMap::validPoint(const Eigen::Vector3d& p_W) const {
  // OctoMap keys are 16 bits: the tree spans +-32768 voxels around the origin.
  const double extent = map_ ? 32768.0 * map_->getResolution() : 1e4;
  return p_W.allFinite() && p_W.cwiseAbs().maxCoeff() < extent;
}

CellIndex CostMap::cellOf(const Eigen::Vector3d& p_W) const {
  const double r = config_.resolution_m;
  return {static_cast<std::int32_t>(std::floor(p_W.x() / r)),
          static_cast<std::int32_t>(std::floor(p_W.y() / r)),
          static_cast<std::int32_t>(std::floor(p_W.z() / r))};
}

Eigen::Vector3d CostMap::centreOf(const CellIndex& c) const {
  const double r = config_.resolution_m;
  return {(c.x + 0.5) * r, (c.y + 0.5) * r, (c.z + 0.5) * r};
}

CellState CostMap::state(const CellIndex& c) const {
  if (map_ == nullptr) return CellState::kUnknown;
  // Planning cell c is octree node (key >> shift_) at depth (tree depth - shift_).
  const std::int64_t half = 32768 >> shift_;
  const std::int64_t jx = c.x + half, jy = c.y + half, jz = c.z + half;
  const std::int64_t jmax = 65536 >> shift_;
  if (jx < 0 || jy < 0 || jz < 0 || jx >= jmax || jy >= jmax || jz >= jmax)
    return CellState::kUnknown;
  const octomap::OcTreeKey key(static_cast<octomap::key_type>(jx << shift_),
                               static_cast<octomap::key_type>(jy << shift_),
                               static_cast<octomap::key_type>(jz << shift_));
  const octomap::OcTreeNode* node = map_->search(key, map_->getTreeDepth() - shift_);
  if (node == nullptr) return CellState::kUnknown;
  return map_->isNodeOccupied(node) ? CellState::kOccupied : CellState::kFree;
}

CellState CostMap::stateVia(const CellIndex& c, BlockNodeMemo& memo) const {
  const unsigned depth = map_->getTreeDepth() - shift_;
  const std::int64_t half = 32768 >> shift_;
  if (depth < 3 || half % 8 != 0) return state(c);  // blocks not aligned with octree nodes
  const std::uint64_t bk = blockKey(c);
  if (bk != memo.block) {
    memo.block = bk;
    memo.node = nullptr;
    const std::int64_t jx = (c.x & ~7) + half, jy = (c.y & ~7) + half, jz = (c.z & ~7) + half;
    const std::int64_t jmax = 65536 >> shift_;
    if (jx >= 0 && jy >= 0 && jz >= 0 && jx < jmax && jy < jmax && jz < jmax)
      memo.node = map_->search(octomap::OcTreeKey(static_cast<octomap::key_type>(jx << shift_),
                                                  static_cast<octomap::key_type>(jy << shift_),
                                                  static_cast<octomap::key_type>(jz << shift_)),
                               depth - 3);
  }
  // As OcTree::search at the planning depth: a missing child is unknown, a
  // leaf above the planning depth (pruned) gives its own state.
  const octomap::OcTreeNode* n = memo.node;
  if (n == nullptr) return CellState::kUnknown;
  const int lx = c.x & 7, ly = c.y & 7, lz = c.z & 7;
  for (int b = 2; b >= 0 && map_->nodeHasChildren(n); --b) {
    const unsigned ci = static_cast<unsigned>(((lx >> b) & 1) | (((ly >> b) & 1) << 1) | (((lz >> b) & 1) << 2));
    if (!map_->nodeChildExists(n, ci)) return CellState::kUnknown;
    n = map_->getNodeChild(n, ci);
  }
  return map_->isNodeOccupied(n) ? CellState::kOccupied : CellState::kFree;
}

bool CostMap::isOccupiedCell(const CellIndex& c) const {
  const std::uint8_t* v = occupied_.find(packCell(c));
  return v != nullptr && *v == 1;
}

int CostMap::distanceSq(const CellIndex& c) const {
  const std::uint32_t* bi = block_of_.find(blockKey(c));
  if (bi == nullptr) return -1;
  const std::uint16_t v = blocks_[*bi][localIndex(c)];
  return v == kNoDist ? -1 : static_cast<int>(v);
}

void CostMap::build(const octomap::OcTree& map) {
  const double ratio = config_.resolution_m / map.getResolution();
  const double k = std::log2(ratio);
  if (ratio < 1.0 - 1e-9 || std::fabs(k - std::round(k)) > 1e-6 ||
      std::round(k) >= map.getTreeDepth())
    throw PlannerConfigError("planner.resolution_m (" + num(config_.resolution_m) +
                             ") must be the map resolution (" + num(map.getResolution()) +
                             ") times a power of two");
  shift_ = static_cast<unsigned>(std::lround(k));
  map_ = &map;
  occupied_.clear();
  block_of_.clear();
  blocks_.clear();
  cache_.assign(static_cast<std::size_t>(config_.cost_cache_blocks), CacheBlock{});
  occupied_count_ = 0;
  seen_map_size_ = map.size();
  ++builds_;
  ++version_;

  const unsigned depth = map.getTreeDepth() - shift_;
  const double res = config_.resolution_m;
  for (auto it = map.begin_leafs(depth), end = map.end_leafs(); it != end; ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    // A pruned node above the planning depth covers several planning cells.
    const double size = it.getSize();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const octomap::point3d c = it.getCoordinate();
    const CellIndex c0 = cellOf(Eigen::Vector3d(c.x() - 0.5 * size + 0.5 * res,
                                                c.y() - 0.5 * size + 0.5 * res,
                                                c.z() - 0.5 * size + 0.5 * res));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) {
          if (occupied_.insert(packCell(c0 + CellIndex{i, j, l}), 1).second) ++occupied_count_;
        }
  }

  // Distance layer by dilation from surface cells only: the nearest occupied
  // cell to any non-occupied cell always has a non-occupied 6-neighbour.
  std::vector<CellIndex> occ;
  occ.reserve(occupied_count_);
  occupied_.forEach([&](std::uint64_t key, std::uint8_t) { occ.push_back(unpackCell(key)); });
  static const CellIndex k6[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const CellIndex& c : occ) {
    bool surface = false;
    for (const CellIndex& d : k6)
      if (!isOccupiedCell(c + d)) {
        surface = true;
        break;
      }
    if (surface)
      addOccupied(c, nullptr);
    else
      *distSlot(c, true) = 0;
  }

  // Search bound: bounding box of the known map plus a margin.
  double x0, y0, z0, x1, y1, z1;
  map.getMetricMin(x0, y0, z0);
  map.getMetricMax(x1, y1, z1);
  const double m = config_.bound_margin_m;
  if (map.size() == 0) {
    x0 = y0 = z0 = x1 = y1 = z1 = 0.0;
  }
  bound_min_ = cellOf(Eigen::Vector3d(x0 - m, y0 - m, z0 - m));
  bound_max_ = cellOf(Eigen::Vector3d(x1 + m, y1 + m, z1 + m));
}

void CostMap::addOccupied(const CellIndex& c, std::vector<CellIndex>* touched) {
  // Offsets in x, y, z order: consecutive cells mostly share a block, so the
  // block is looked up once per run instead of once per cell.
  std::uint64_t last = map_core::kNoKey;
  std::uint16_t* base = nullptr;
  for (const Offset& o : offsets_xyz_) {
    const CellIndex n = c + o.d;
    const std::uint64_t bk = blockKey(n);
    if (bk != last) {
      base = distSlot({n.x & ~7, n.y & ~7, n.z & ~7}, true);  // slot 0 of the block
      last = bk;
    }
    std::uint16_t& v = base[localIndex(n)];
    if (static_cast<int>(v) > o.dist_sq) {  // kNoDist is larger than any distance
      v = static_cast<std::uint16_t>(o.dist_sq);
      if (touched) touched->push_back(n);
    }
  }
}

void CostMap::recomputeAround(const CellIndex& c, std::vector<CellIndex>& touched) {
  // c stopped being occupied: every cell whose nearest occupied cell may have
  // been c (stored distance equals its distance to c) is recomputed by a
  // nearest-first scan of its neighbourhood. No occupied cell is nearer to
  // such a cell than c was (its stored distance is the minimum), so the
  // scan starts at that distance. Offsets in x, y, z order: the distance
  // block is looked up once per run of cells (as in addOccupied).
  std::uint64_t last = map_core::kNoKey;
  std::uint16_t* base = nullptr;
  for (const Offset& o : offsets_xyz_) {
    const CellIndex n = c + o.d;
    const std::uint64_t bk = blockKey(n);
    if (bk != last) {
      base = distSlot({n.x & ~7, n.y & ~7, n.z & ~7}, false);
      last = bk;
    }
    if (base == nullptr) continue;
    std::uint16_t& v = base[localIndex(n)];
    if (v == kNoDist || static_cast<int>(v) != o.dist_sq) continue;
    std::uint16_t best = kNoDist;
    for (std::size_t i = first_at_d2_[v]; i < offsets_.size(); ++i) {
      const Offset& q = offsets_[i];
      if (isOccupiedCell(n + q.d)) {
        best = static_cast<std::uint16_t>(q.dist_sq);
        break;  // offsets sorted by distance
      }
    }
    v = best;  // isOccupiedCell() does not touch the blocks: v stays valid
    touched.push_back(n);
  }
}

void CostMap::growBoundTo(const CellIndex& c) {
  const int m = static_cast<int>(std::ceil(config_.bound_margin_m / config_.resolution_m));
  bound_min_.x = std::min(bound_min_.x, c.x - m);
  bound_min_.y = std::min(bound_min_.y, c.y - m);
  bound_min_.z = std::min(bound_min_.z, c.z - m);
  bound_max_.x = std::max(bound_max_.x, c.x + m);
  bound_max_.y = std::max(bound_max_.y, c.y + m);
  bound_max_.z = std::max(bound_max_.z, c.z + m);
}

bool CostMap::update(const std::vector<octomap::OcTreeKey>& changed,
                     std::vector<CellIndex>& cost_changed) {
  if (map_ == nullptr) throw PlannerConfigError("planner: update() before build()");
  // Scratch sets hold one update's cells only: their memory is bounded by
  // the largest scan, not by the mission.
  stamp_.clear();
  processed_.clear();
  ++version_;
  seen_map_size_ = map_->size();
  bool bound_grew = false;
  std::vector<CellIndex> touched;
  auto mark = [&](const CellIndex& c) {
    if (!stamp_.insert(packCell(c), 1).second) return;
    const std::uint64_t bk = blockKey(c);
    CacheBlock& b = cache_[slotOf(bk)];
    if (b.key == bk) b.cost[localIndex(c)] = kUncached;
    cost_changed.push_back(c);
  };
  const std::int32_t half = 32768 >> shift_;
  BlockNodeMemo memo;
  for (const octomap::OcTreeKey& k : changed) {
    const CellIndex c{static_cast<std::int32_t>(k[0] >> shift_) - half,
                      static_cast<std::int32_t>(k[1] >> shift_) - half,
                      static_cast<std::int32_t>(k[2] >> shift_) - half};
    // Several fine keys map to one planning cell: handle each cell once.
    if (!processed_.insert(packCell(c), 1).second) continue;
    if (!inBound(c)) {
      growBoundTo(c);
      bound_grew = true;
    }
    const bool now_occ = stateVia(c, memo) == CellState::kOccupied;
    const bool was_occ = isOccupiedCell(c);
    if (now_occ && !was_occ) {
      auto [v, inserted] = occupied_.insert(packCell(c), 1);
      *v = 1;
      ++occupied_count_;
      (void)inserted;
      addOccupied(c, &touched);
    } else if (!now_occ && was_occ) {
      *occupied_.find(packCell(c)) = 0;
      --occupied_count_;
      recomputeAround(c, touched);
    }
    mark(c);  // free <-> unknown changes the cost without touching the layer
    for (const CellIndex& t : touched) mark(t);
    touched.clear();
  }
  if (bound_grew) ++bound_version_;
  return bound_grew;
}

// The paper's per-voxel D*+ cost C_n (Sec. 6.2 "Incrementally Built Map Based
// Planning", unnumbered): 1 free, C_o occupied, C_u unknown, + c_u/(d+1) if d < r.
double CostMap::costFromState(CellState s, int d2) const {
  // Not the bound: cost() applies it, so that the cache never holds an inf
  // that a later bound growth would make stale.
  if (d2 >= 0 && d2 < blocked_dist_sq_) return kInf;  // no clearance for the vehicle
  double cost = s == CellState::kFree       ? 1.0
                : s == CellState::kOccupied ? config_.cost_occupied
                                            : config_.cost_unknown;
  // Risk layer, added once per cell (paper D*+ cost, d < r): C_u / (d + 1),
  // tabulated by d^2. The paper (Sec. 6.2, the unnumbered cost C_n) writes the
  // numerator c_u and d as the distance "in Voxels"; here C_u and the Euclidean
  // distance in planning cells.
  if (d2 >= 0) cost += risk_by_d2_[static_cast<std::size_t>(d2)];
  return cost;
}

void CostMap::fillStates(const octomap::OcTreeNode* node, unsigned level, int ox, int oy, int oz,
                         std::array<CellState, kBlockCells>& out) const {
  // node covers the cells [o, o + 8 >> level) of the block; a leaf (pruned
  // or at the planning depth) gives its state to all of them, a missing
  // child leaves them unknown (the array starts unknown).
  const int n = 8 >> level;
  if (level == 3 || !map_->nodeHasChildren(node)) {
    const CellState s = map_->isNodeOccupied(node) ? CellState::kOccupied : CellState::kFree;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          out[localIndex({ox + i, oy + j, oz + k})] = s;
    return;
  }
  const int h = n / 2;
  for (unsigned ci = 0; ci < 8; ++ci) {  // OctoMap child order: bit 0 x, bit 1 y, bit 2 z
    if (!map_->nodeChildExists(node, ci)) continue;
    fillStates(map_->getNodeChild(node, ci), level + 1, ox + ((ci & 1) ? h : 0),
               oy + ((ci & 2) ? h : 0), oz + ((ci & 4) ? h : 0), out);
  }
}

void CostMap::fillBlock(CacheBlock& b, std::uint64_t key, const CellIndex& origin) {
  // One descent to the block's octree node, then its 8^3 cells, instead of
  // a full search per cell.
  ++cache_fills_;
  b.key = key;
  std::array<CellState, kBlockCells>& states = b.state;
  states.fill(CellState::kUnknown);
  const unsigned depth = map_->getTreeDepth() - shift_;
  const std::int64_t half = 32768 >> shift_;
  const std::int64_t jx = origin.x + half, jy = origin.y + half, jz = origin.z + half;
  const std::int64_t jmax = 65536 >> shift_;
  if (depth < 3 || half % 8 != 0) {  // blocks not aligned with octree nodes: per cell
    for (std::size_t i = 0; i < kBlockCells; ++i) b.cost[i] = kUncached;
    return;
  }
  if (jx >= 0 && jy >= 0 && jz >= 0 && jx < jmax && jy < jmax && jz < jmax) {
    const octomap::OcTreeKey k(static_cast<octomap::key_type>(jx << shift_),
                               static_cast<octomap::key_type>(jy << shift_),
                               static_cast<octomap::key_type>(jz << shift_));
    if (const octomap::OcTreeNode* node = map_->search(k, depth - 3)) {
      fillStates(node, 0, 0, 0, 0, states);
    }
  }
  const std::uint32_t* bi = block_of_.find(key);
  const Block* dist = bi ? &blocks_[*bi] : nullptr;
  for (std::size_t li = 0; li < kBlockCells; ++li) {
    const std::uint16_t d = dist ? (*dist)[li] : kNoDist;
    b.cost[li] = static_cast<float>(costFromState(states[li], d == kNoDist ? -1 : int(d)));
  }
}

CostMap::CacheBlock& CostMap::cacheBlock(const CellIndex& c) {
  const std::uint64_t bk = blockKey(c);
  CacheBlock& b = cache_[slotOf(bk)];
  if (b.key != bk) fillBlock(b, bk, {c.x & ~7, c.y & ~7, c.z & ~7});
  return b;
}

double CostMap::costSlow(const CellIndex& c) {
  CacheBlock& b = cacheBlock(c);
  const std::size_t li = localIndex(c);
  float& v = b.cost[li];
  if (v == kUncached) {
    b.state[li] = state(c);
    v = static_cast<float>(costFromState(b.state[li], distanceSq(c)));
  }
  return v;
}

CellState CostMap::cachedState(const CellIndex& c) {
  if (map_ == nullptr || !inBound(c)) return state(c);
  cost(c);  // fills the cell's cache entry
  return cacheBlock(c).state[localIndex(c)];
}

bool CostMap::stale(const octomap::OcTree& map) const {
  return map_ != &map || map.size() != seen_map_size_;
}

std::size_t CostMap::memoryBytes() const {
  return occupied_.memoryBytes() + block_of_.memoryBytes() + blocks_.capacity() * sizeof(Block) +
         cacheBytes() + stamp_.memoryBytes() + processed_.memoryBytes() +
         offsets_.capacity() * sizeof(Offset) * 2;
}

bool CostMap::snap(const CellIndex& c, double radius_m, CellIndex& out) {
  const double r_cells = radius_m / config_.resolution_m;
  const int r2 = static_cast<int>(std::floor(r_cells * r_cells + 1e-9));
  const int n = static_cast<int>(std::ceil(r_cells));
  // Nearest first: a small radius keeps this scan tiny.
  std::vector<Offset> cand;
  for (int dx = -n; dx <= n; ++dx)
    for (int dy = -n; dy <= n; ++dy)
      for (int dz = -n; dz <= n; ++dz) {
        const int d2 = dx * dx + dy * dy + dz * dz;
        if (d2 <= r2) cand.push_back({{dx, dy, dz}, d2});
      }
  std::stable_sort(cand.begin(), cand.end(),
                   [](const Offset& a, const Offset& b) { return a.dist_sq < b.dist_sq; });
  for (const Offset& o : cand) {
    const CellIndex q = c + o.d;
    if (cachedState(q) == CellState::kFree && traversable(q)) {
      out = q;
      return true;
    }
  }
  return false;
}

}  // namespace mcq::planner
