#include "explorer/frontier_store.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcq::explorer {

namespace {
constexpr long kBucketOffset = 1L << 20;  // 21 bits a coordinate
using map_core::blockKey;
unsigned cellIndex(const octomap::OcTreeKey& k) { return static_cast<unsigned>(map_core::indexInBlock(k)); }
octomap::key_type keyOf(double coord_m, double res_m) {
  // OcTree::coordToKey at full depth, clamped to the key range.
  const double k = std::floor(coord_m / res_m) + 32768.0;
  return static_cast<octomap::key_type>(std::clamp(k, 0.0, 65535.0));
}
// A fresh (value-initialised) slot of a pool: a released one if any, else a new one.
template <typename T>
std::uint32_t takeSlot(std::vector<T>& pool, std::vector<std::uint32_t>& released) {
  if (released.empty()) {
    pool.emplace_back();
    return static_cast<std::uint32_t>(pool.size() - 1);
  }
  const std::uint32_t i = released.back();
  released.pop_back();
  pool[i] = T{};
  return i;
}

}  // namespace

FrontierStore::FrontierStore(double cluster_size_m, int unmark_after_changes, double view_point_clearance_m,
                             double view_point_max_shift_m)
    : cluster_size_m_(cluster_size_m),
      unmark_after_changes_(unmark_after_changes),
      vp_clearance_m_(view_point_clearance_m),
      vp_shift_m_(view_point_max_shift_m) {}

void FrontierStore::clearViewPoint(CellStateReader& reader, Bucket& b) {
  if (!vp_.enabled()) return;
  const Eigen::Vector3d& v = b.info.view_point_W;
  octomap::OcTreeKey k;
  if (!reader.tree().coordToKeyChecked(v.x(), v.y(), v.z(), k)) return;
  octomap::OcTreeKey clear;
  // Unmoved: keep the point as it was (its cell's centre in float, from keyToCoord).
  if (vp_.find(reader, k, clear) && !(clear == k)) b.info.view_point_W = centreOf(clear);
}

Eigen::Vector3d FrontierStore::centreOf(const octomap::OcTreeKey& k) const {
  // OcTreeBaseImpl::keyToCoord: (key - tree_max_val + 0.5) * resolution.
  const auto c = [this](octomap::key_type v) {
    return (static_cast<double>(static_cast<int>(v) - 32768) + 0.5) * resolution_m_;
  };
  return {c(k[0]), c(k[1]), c(k[2])};
}

ClusterId FrontierStore::bucketOf(long ix, long iy, long iz) const {
  return static_cast<ClusterId>(ix + kBucketOffset) |
         (static_cast<ClusterId>(iy + kBucketOffset) << 21) |
         (static_cast<ClusterId>(iz + kBucketOffset) << 42);
}

ClusterId FrontierStore::bucketOf(const Eigen::Vector3d& p_W) const {
  return bucketOf(static_cast<long>(std::floor(p_W.x() / cluster_size_m_)),
                  static_cast<long>(std::floor(p_W.y() / cluster_size_m_)),
                  static_cast<long>(std::floor(p_W.z() / cluster_size_m_)));
}

ClusterId FrontierStore::clusterIdOf(const Eigen::Vector3d& p_W) const { return bucketOf(p_W); }

FrontierStore::Bucket* FrontierStore::bucket(ClusterId id) {
  const std::uint32_t* i = bucket_index_.find(id);
  return i ? &buckets_[*i] : nullptr;
}

FrontierStore::Block* FrontierStore::blockOf(const octomap::OcTreeKey& key) {
  const std::uint32_t* i = block_index_.find(blockKey(key));
  return i ? &blocks_[*i] : nullptr;
}

const FrontierStore::Block* FrontierStore::blockOf(const octomap::OcTreeKey& key) const {
  return const_cast<FrontierStore*>(this)->blockOf(key);
}

bool FrontierStore::add(const octomap::OcTreeKey& key, int unknown_neighbours) {
  bool new_block = false;
  const std::uint32_t bi = block_index_.insert(blockKey(key), new_block);
  if (new_block) {  // a fresh block: a released slot (reset) or the next one
    if (bi == blocks_.size())
      blocks_.emplace_back();
    else
      blocks_[bi] = Block{};
  }
  Block& blk = blocks_[bi];
  const unsigned c = cellIndex(key);
  blk.unknown[c] = static_cast<std::int8_t>(unknown_neighbours);
  const std::uint64_t bit = std::uint64_t{1} << (c & 63u);
  if (blk.bits[c >> 6] & bit) return false;  // merged back: count refreshed
  blk.bits[c >> 6] |= bit;
  ++blk.members;
  ++num_cells_;
  const Eigen::Vector3d p = centreOf(key);
  const ClusterId id = bucketOf(p);
  auto [ui_ptr, new_bucket] = bucket_index_.insert(id, 0);
  std::uint32_t& ui = *ui_ptr;
  if (new_bucket) {
    ui = takeSlot(buckets_, free_buckets_);
    buckets_[ui].info.id = id;
    buckets_[ui].info.inaccessible = inaccessible_.count(id) > 0;
  }
  Bucket& b = buckets_[ui];
  ++b.cells;
  for (int a = 0; a < 3; ++a) b.sum_key[a] += static_cast<int>(key[a]) - 32768;
  b.dirty = true;
  return true;
}

bool FrontierStore::contains(const octomap::OcTreeKey& key) const {
  const Block* b = blockOf(key);
  const unsigned c = cellIndex(key);
  return b != nullptr && ((b->bits[c >> 6] >> (c & 63u)) & 1u) != 0;
}

std::int8_t* FrontierStore::unknownNeighbours(const octomap::OcTreeKey& key) {
  Block* b = blockOf(key);
  const unsigned c = cellIndex(key);
  if (b == nullptr || ((b->bits[c >> 6] >> (c & 63u)) & 1u) == 0) return nullptr;
  return &b->unknown[c];
}

bool FrontierStore::storedNeighbourhood(const octomap::OcTreeKey& key, std::int8_t* out[27]) {
  const unsigned lx = key[0] & 7u, ly = key[1] & 7u, lz = key[2] & 7u;
  if (lx - 1u < 6u && ly - 1u < 6u && lz - 1u < 6u) {  // all 27 in the key's block
    Block* b = blockOf(key);
    if (b == nullptr) return false;
    // Most changed cells have no stored neighbour: test the 3x3 rows (y, z) of
    // the three words x - 1..x + 1 at once first.
    const std::uint64_t rows3 = std::uint64_t{0x070707} << (((ly - 1u) << 3) | (lz - 1u));
    if (((b->bits[lx - 1u] | b->bits[lx] | b->bits[lx + 1u]) & rows3) == 0) return false;
    bool any = false;
    int i = 0;
    for (unsigned x = lx - 1; x <= lx + 1; ++x)
      for (unsigned y = ly - 1; y <= ly + 1; ++y) {
        const unsigned row = (x << 6) | (y << 3);
        for (unsigned z = lz - 1; z <= lz + 1; ++z, ++i) {
          const unsigned c = row | z;
          const bool s = ((b->bits[c >> 6] >> (c & 63u)) & 1u) != 0;
          out[i] = s ? &b->unknown[c] : nullptr;
          any = any || s;
        }
      }
    return any;
  }
  // Across block borders: at most 2 blocks an axis (the one of key - 1 and the
  // next; a neighbour off the key range is never stored), each looked up once.
  int sel[3][3];
  unsigned loc[3][3];
  bool ok[3][3];
  int nblk[3];
  for (int a = 0; a < 3; ++a) {
    const int lo = static_cast<int>(key[a]) - 1;
    for (int j = 0; j < 3; ++j) {
      const int c = lo + j;
      ok[a][j] = c >= 0 && c <= 0xFFFF;
      sel[a][j] = (c >> 3) - (lo >> 3);
      loc[a][j] = static_cast<unsigned>(c) & 7u;
    }
    nblk[a] = sel[a][2] + 1;
  }
  Block* blk[8] = {};
  bool any_block = false;
  for (int bx = 0; bx < nblk[0]; ++bx)
    for (int by = 0; by < nblk[1]; ++by)
      for (int bz = 0; bz < nblk[2]; ++bz) {
        const int x = key[0] - 1 + 8 * bx, y = key[1] - 1 + 8 * by, z = key[2] - 1 + 8 * bz;
        if (x < 0 || y < 0 || z < 0 || x > 0xFFFF || y > 0xFFFF || z > 0xFFFF) continue;
        Block* b = blockOf(octomap::OcTreeKey(static_cast<octomap::key_type>(x),
                                              static_cast<octomap::key_type>(y),
                                              static_cast<octomap::key_type>(z)));
        blk[bx | (by << 1) | (bz << 2)] = b;
        any_block = any_block || b != nullptr;
      }
  if (!any_block) return false;
  // The same quick test per block: its part of the 3x3x3 cube as a mask of
  // rows (y, z) over its words x.
  bool maybe = false;
  for (int bx = 0; bx < nblk[0] && !maybe; ++bx)
    for (int by = 0; by < nblk[1] && !maybe; ++by)
      for (int bz = 0; bz < nblk[2] && !maybe; ++bz) {
        const Block* b = blk[bx | (by << 1) | (bz << 2)];
        if (b == nullptr) continue;
        std::uint64_t rows = 0;
        for (int jy = 0; jy < 3; ++jy) {
          if (!ok[1][jy] || sel[1][jy] != by) continue;
          for (int jz = 0; jz < 3; ++jz)
            if (ok[2][jz] && sel[2][jz] == bz) rows |= std::uint64_t{1} << ((loc[1][jy] << 3) | loc[2][jz]);
        }
        for (int jx = 0; jx < 3 && !maybe; ++jx)
          maybe = ok[0][jx] && sel[0][jx] == bx && (b->bits[loc[0][jx]] & rows) != 0;
      }
  if (!maybe) return false;
  bool any = false;
  int i = 0;
  for (int jx = 0; jx < 3; ++jx)
    for (int jy = 0; jy < 3; ++jy)
      for (int jz = 0; jz < 3; ++jz, ++i) {
        out[i] = nullptr;
        if (!ok[0][jx] || !ok[1][jy] || !ok[2][jz]) continue;
        Block* b = blk[sel[0][jx] | (sel[1][jy] << 1) | (sel[2][jz] << 2)];
        if (b == nullptr) continue;
        const unsigned c = (loc[0][jx] << 6) | (loc[1][jy] << 3) | loc[2][jz];
        if (((b->bits[c >> 6] >> (c & 63u)) & 1u) == 0) continue;
        out[i] = &b->unknown[c];
        any = true;
      }
  return any;
}

bool FrontierStore::remove(const octomap::OcTreeKey& key) {
  const std::uint32_t* found = block_index_.find(blockKey(key));
  if (found == nullptr) return false;
  const std::uint32_t bi = *found;
  Block& blk = blocks_[bi];
  const unsigned c = cellIndex(key);
  const std::uint64_t bit = std::uint64_t{1} << (c & 63u);
  if ((blk.bits[c >> 6] & bit) == 0) return false;
  blk.bits[c >> 6] &= ~bit;
  --num_cells_;
  if (--blk.members == 0) {
    block_index_.erase(blockKey(key));  // bi is handed out again
  }
  const Eigen::Vector3d p = centreOf(key);
  const ClusterId id = bucketOf(p);
  const std::uint32_t ui = *bucket_index_.find(id);
  Bucket& b = buckets_[ui];
  --b.cells;
  for (int a = 0; a < 3; ++a) b.sum_key[a] -= static_cast<int>(key[a]) - 32768;
  b.dirty = true;
  if (b.cells == 0) {
    free_buckets_.push_back(ui);
    bucket_index_.erase(id);
  }
  return true;
}

template <class F>
void FrontierStore::forEachIn(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi,
                              F&& f) const {
  for (unsigned bx = lo[0] >> 3; bx <= static_cast<unsigned>(hi[0] >> 3); ++bx)
    for (unsigned by = lo[1] >> 3; by <= static_cast<unsigned>(hi[1] >> 3); ++by)
      for (unsigned bz = lo[2] >> 3; bz <= static_cast<unsigned>(hi[2] >> 3); ++bz) {
        const std::uint32_t* bi = block_index_.find(map_core::packCell(
            {static_cast<std::int32_t>(bx), static_cast<std::int32_t>(by), static_cast<std::int32_t>(bz)}));
        if (bi == nullptr) continue;
        const Block& b = blocks_[*bi];
        for (unsigned w = 0; w < 8; ++w) {
          const unsigned x = bx * 8u + w;
          if (x < lo[0] || x > hi[0]) continue;
          for (std::uint64_t bits = b.bits[w]; bits != 0; bits &= bits - 1) {
            const unsigned yz = static_cast<unsigned>(__builtin_ctzll(bits));
            const unsigned y = by * 8u + (yz >> 3), z = bz * 8u + (yz & 7u);
            if (y < lo[1] || y > hi[1] || z < lo[2] || z > hi[2]) continue;
            f(octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                 static_cast<octomap::key_type>(z)));
          }
        }
      }
}

std::size_t FrontierStore::removeWithin(const Eigen::Vector3d& p_W, double radius_m) {
  if (radius_m <= 0.0 || num_cells_ == 0) return 0;
  const double r2 = radius_m * radius_m;
  const octomap::OcTreeKey lo(keyOf(p_W.x() - radius_m, resolution_m_),
                              keyOf(p_W.y() - radius_m, resolution_m_),
                              keyOf(p_W.z() - radius_m, resolution_m_));
  const octomap::OcTreeKey hi(keyOf(p_W.x() + radius_m, resolution_m_),
                              keyOf(p_W.y() + radius_m, resolution_m_),
                              keyOf(p_W.z() + radius_m, resolution_m_));
  std::vector<octomap::OcTreeKey> doomed;
  forEachIn(lo, hi, [&](const octomap::OcTreeKey& k) {
    if ((centreOf(k) - p_W).squaredNorm() < r2) doomed.push_back(k);
  });
  std::size_t removed = 0;
  for (const auto& k : doomed) removed += remove(k) ? 1 : 0;
  return removed;
}

void FrontierStore::noteMapChange(const Eigen::Vector3d& p_W) {
  if (inaccessible_.empty()) return;
  // Changes come in runs within one cube (the mapper logs them in Morton
  // order): count a run, then add it to the cube's total.
  const ClusterId id = bucketOf(p_W);
  if (id == last_cube_) {
    ++last_cube_pending_;
    return;
  }
  if (last_cube_pending_ > 0) *cube_changes_.insert(last_cube_, 0).first += last_cube_pending_;
  last_cube_ = id;
  last_cube_pending_ = 1;
}

void FrontierStore::flushMapChanges() {
  if (last_cube_pending_ > 0) *cube_changes_.insert(last_cube_, 0).first += last_cube_pending_;
  last_cube_ = ~0ull;
  last_cube_pending_ = 0;
  if (cube_changes_.size() == 0) return;
  // A change in the cluster's cube or in one of the 26 cubes around it counts;
  // a mark is lifted once its count is used up (the same as counting change by
  // change: nothing reads the marks between two flushes).
  for (auto it = inaccessible_.begin(); it != inaccessible_.end();) {
    const ClusterId id = it->first;
    const long cx = static_cast<long>(id & 0x1FFFFF) - kBucketOffset;
    const long cy = static_cast<long>((id >> 21) & 0x1FFFFF) - kBucketOffset;
    const long cz = static_cast<long>((id >> 42) & 0x1FFFFF) - kBucketOffset;
    long n = 0;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz)
          if (const int* c = cube_changes_.find(bucketOf(cx + dx, cy + dy, cz + dz))) n += *c;
    if (n < it->second) {
      it->second -= static_cast<int>(n);
      ++it;
      continue;
    }
    if (Bucket* b = bucket(id)) b->info.inaccessible = false;
    it = inaccessible_.erase(it);
  }
  cube_changes_.clear();
}

bool FrontierStore::markInaccessible(ClusterId id) {
  Bucket* b = bucket(id);
  if (b == nullptr) return false;
  b->info.inaccessible = true;
  inaccessible_[id] = unmark_after_changes_;
  return true;
}

void FrontierStore::refresh(CellStateReader& reader) {
  if (vp_clearance_m_ > 0.0 && vp_resolution_m_ != resolution_m_) {
    vp_ = ViewPointClearance(vp_clearance_m_, vp_shift_m_, resolution_m_);
    vp_resolution_m_ = resolution_m_;
  }
  // The changed clusters in id order (z, then y, then x of their cube), not hash
  // order: neighbours one after the other read the same map blocks (the reader's
  // recent-block cache hits). Each view point depends only on the map and its
  // own cluster, so the order changes no result.
  dirty_.clear();
  bucket_index_.forEach([&](std::uint64_t, std::uint32_t ui) {
    if (buckets_[ui].dirty) dirty_.push_back(ui);
  });
  std::sort(dirty_.begin(), dirty_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return buckets_[a].info.id < buckets_[b].info.id; });
  for (const std::uint32_t ui : dirty_) refreshOne(reader, buckets_[ui]);
}

void FrontierStore::refreshOne(CellStateReader& reader, Bucket& b) {
  const octomap::OcTree& tree = reader.tree();
  {
    b.dirty = false;
    b.info.num_cells = b.cells;
    // Centroid of the members' centres, from the exact key sums.
    for (int a = 0; a < 3; ++a)
      b.info.centroid_W[a] =
          (static_cast<double>(b.sum_key[a]) / static_cast<double>(b.cells) + 0.5) * resolution_m_;
    // View point: the centroid's cell if free, else the free cell of its 3x3x3
    // neighbourhood nearest the centroid, else the member nearest the centroid
    // (members are free cells by definition).
    const Eigen::Vector3d& c = b.info.centroid_W;
    octomap::OcTreeKey ck;
    if (tree.coordToKeyChecked(c.x(), c.y(), c.z(), ck)) {
      CellState nb[27];
      reader.neighbourhood(ck, nb);
      double best_nb = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 27; ++i) {
        if (nb[i] != CellState::Free) continue;
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(ck[0] + i / 9 - 1),
                                   static_cast<octomap::key_type>(ck[1] + (i / 3) % 3 - 1),
                                   static_cast<octomap::key_type>(ck[2] + i % 3 - 1));
        const octomap::point3d p = tree.keyToCoord(k);
        const Eigen::Vector3d q(p.x(), p.y(), p.z());
        const double d2 = i == 13 ? -1.0 : (q - c).squaredNorm();  // own cell first
        if (d2 < best_nb) {
          best_nb = d2;
          b.info.view_point_W = q;
        }
      }
      if (best_nb < std::numeric_limits<double>::infinity()) {
        clearViewPoint(reader, b);
        return;
      }
    }
    // The members: the stored cells of the cluster's cube (ties, common on the
    // grid: the least key, x major).
    const long ix = static_cast<long>(b.info.id & 0x1FFFFF) - kBucketOffset;
    const long iy = static_cast<long>((b.info.id >> 21) & 0x1FFFFF) - kBucketOffset;
    const long iz = static_cast<long>((b.info.id >> 42) & 0x1FFFFF) - kBucketOffset;
    const double s = cluster_size_m_, e = resolution_m_;  // one cell of slack each side
    const octomap::OcTreeKey lo(keyOf(ix * s - e, e), keyOf(iy * s - e, e), keyOf(iz * s - e, e));
    const octomap::OcTreeKey hi(keyOf((ix + 1) * s + e, e), keyOf((iy + 1) * s + e, e),
                                keyOf((iz + 1) * s + e, e));
    double best = std::numeric_limits<double>::infinity();
    std::uint64_t best_key = 0;
    forEachIn(lo, hi, [&](const octomap::OcTreeKey& k) {
      const Eigen::Vector3d p = centreOf(k);
      if (bucketOf(p) != b.info.id) return;
      const double d2 = (p - c).squaredNorm();
      const std::uint64_t pk = (static_cast<std::uint64_t>(k[0]) << 32) |
                               (static_cast<std::uint64_t>(k[1]) << 16) | k[2];
      if (d2 < best || (d2 == best && pk < best_key)) {
        best = d2;
        best_key = pk;
        b.info.view_point_W = p;
      }
    });
    clearViewPoint(reader, b);
  }
}

std::vector<FrontierCluster> FrontierStore::clusters() const {
  std::vector<FrontierCluster> out;
  out.reserve(bucket_index_.size());
  bucket_index_.forEach([&](std::uint64_t, std::uint32_t ui) { out.push_back(buckets_[ui].info); });
  // Hash-map order is not stable across runs; ids are.
  std::sort(out.begin(), out.end(),
            [](const FrontierCluster& a, const FrontierCluster& b) { return a.id < b.id; });
  return out;
}

const FrontierCluster* FrontierStore::cluster(ClusterId id) const {
  const std::uint32_t* i = bucket_index_.find(id);
  return i ? &buckets_[*i].info : nullptr;
}

}  // namespace mcq::explorer
