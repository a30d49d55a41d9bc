#include "explorer/frontier_store.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcq::explorer {

namespace {
constexpr long kBucketOffset = 1L << 20;  // 21 bits a coordinate
std::uint64_t packKey(const octomap::OcTreeKey& k) {
  return static_cast<std::uint64_t>(k[0]) | (static_cast<std::uint64_t>(k[1]) << 16) |
         (static_cast<std::uint64_t>(k[2]) << 32);
}
std::uint64_t blockOf(const octomap::OcTreeKey& k) {
  return static_cast<std::uint64_t>(k[0] >> 3) | (static_cast<std::uint64_t>(k[1] >> 3) << 16) |
         (static_cast<std::uint64_t>(k[2] >> 3) << 32);
}
unsigned wordOf(const octomap::OcTreeKey& k) { return k[0] & 7u; }
std::uint64_t bitOf(const octomap::OcTreeKey& k) {
  return std::uint64_t{1} << (((k[1] & 7u) << 3) | (k[2] & 7u));
}
octomap::OcTreeKey unpackKey(std::uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p & 0xFFFFu),
                            static_cast<octomap::key_type>((p >> 16) & 0xFFFFu),
                            static_cast<octomap::key_type>((p >> 32) & 0xFFFFu));
}
}  // namespace

FrontierStore::FrontierStore(double cluster_size_m, int unmark_after_changes)
    : cluster_size_m_(cluster_size_m), unmark_after_changes_(unmark_after_changes) {}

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

bool FrontierStore::add(const octomap::OcTreeKey& key, const Eigen::Vector3d& p_W,
                        int unknown_neighbours) {
  const std::uint64_t pk = packKey(key);
  const ClusterId id = bucketOf(p_W);
  bool inserted = false;
  CellEntry& e = cells_.emplace(pk, CellEntry{id, p_W, unknown_neighbours}, inserted);
  if (!inserted) {
    e.unknown = unknown_neighbours;
    return false;
  }
  bool new_block = false;
  bits_.emplace(blockOf(key), BlockBits{}, new_block).w[wordOf(key)] |= bitOf(key);
  auto [it, created] = buckets_.try_emplace(id);
  Bucket& b = it->second;
  if (created) {
    b.info.id = id;
    b.info.inaccessible = inaccessible_.count(id) > 0;
  }
  b.cells.insert(pk);
  for (int a = 0; a < 3; ++a) b.sum_key[a] += static_cast<int>(key[a]) - 32768;
  b.dirty = true;
  return true;
}

bool FrontierStore::stored(const octomap::OcTreeKey& key) const {
  const BlockBits* b = bits_.find(blockOf(key));
  return b != nullptr && (b->w[wordOf(key)] & bitOf(key)) != 0;
}

bool FrontierStore::storedNeighbourhood(const octomap::OcTreeKey& key, bool out[27]) const {
  const unsigned lx = key[0] & 7u, ly = key[1] & 7u, lz = key[2] & 7u;
  bool any = false;
  if (lx - 1u < 6u && ly - 1u < 6u && lz - 1u < 6u) {  // all 27 in the key's block
    const BlockBits* b = bits_.find(blockOf(key));
    if (b == nullptr) return false;
    int i = 0;
    for (unsigned x = lx - 1; x <= lx + 1; ++x)
      for (unsigned y = ly - 1; y <= ly + 1; ++y)
        for (unsigned z = lz - 1; z <= lz + 1; ++z) {
          out[i] = ((b->w[x] >> ((y << 3) | z)) & 1u) != 0;
          any = any || out[i];
          ++i;
        }
    return any;
  }
  // Across block borders: at most 2 blocks an axis (bit a of a block's number:
  // the upper one on axis a), each looked up once.
  bool ok[3][3];
  int sel[3][3];
  unsigned loc[3][3];
  for (int a = 0; a < 3; ++a) {
    const int lo = (static_cast<int>(key[a]) - 1) >> 3;
    for (int j = 0; j < 3; ++j) {
      const int c = static_cast<int>(key[a]) + j - 1;
      ok[a][j] = c >= 0 && c <= 65535;
      sel[a][j] = ok[a][j] ? (c >> 3) - lo : 0;
      loc[a][j] = static_cast<unsigned>(c) & 7u;
    }
  }
  const BlockBits* blocks[8];
  bool have[8] = {};
  int i = 0;
  for (int jx = 0; jx < 3; ++jx)
    for (int jy = 0; jy < 3; ++jy)
      for (int jz = 0; jz < 3; ++jz, ++i) {
        out[i] = false;
        if (!ok[0][jx] || !ok[1][jy] || !ok[2][jz]) continue;
        const int b = sel[0][jx] | (sel[1][jy] << 1) | (sel[2][jz] << 2);
        if (!have[b]) {
          blocks[b] = bits_.find(blockOf(octomap::OcTreeKey(
              static_cast<octomap::key_type>(key[0] + jx - 1),
              static_cast<octomap::key_type>(key[1] + jy - 1),
              static_cast<octomap::key_type>(key[2] + jz - 1))));
          have[b] = true;
        }
        out[i] = blocks[b] != nullptr &&
                 ((blocks[b]->w[loc[0][jx]] >> ((loc[1][jy] << 3) | loc[2][jz])) & 1u) != 0;
        any = any || out[i];
      }
  return any;
}

bool FrontierStore::remove(const octomap::OcTreeKey& key) {
  if (!stored(key)) return false;  // the common case, without probing cells_
  const std::uint64_t pk = packKey(key);
  const CellEntry* e = cells_.find(pk);
  if (e == nullptr) return false;
  BlockBits* bits = bits_.find(blockOf(key));
  bits->w[wordOf(key)] &= ~bitOf(key);
  bool empty = true;
  for (std::uint64_t w : bits->w) empty = empty && w == 0;
  if (empty) bits_.erase(blockOf(key));
  const auto bit = buckets_.find(e->cluster);
  Bucket& b = bit->second;
  b.cells.erase(pk);
  for (int a = 0; a < 3; ++a) b.sum_key[a] -= static_cast<int>(key[a]) - 32768;
  b.dirty = true;
  if (b.cells.empty()) buckets_.erase(bit);
  cells_.erase(pk);
  return true;
}

bool FrontierStore::contains(const octomap::OcTreeKey& key) const { return stored(key); }

int* FrontierStore::unknownNeighbours(const octomap::OcTreeKey& key) {
  if (!stored(key)) return nullptr;
  CellEntry* e = cells_.find(packKey(key));
  return e ? &e->unknown : nullptr;
}

std::size_t FrontierStore::removeWithin(const Eigen::Vector3d& p_W, double radius_m) {
  if (radius_m <= 0.0) return 0;
  std::size_t removed = 0;
  const double r2 = radius_m * radius_m;
  const auto lo = [&](double v) { return static_cast<long>(std::floor((v - radius_m) / cluster_size_m_)); };
  const auto hi = [&](double v) { return static_cast<long>(std::floor((v + radius_m) / cluster_size_m_)); };
  std::vector<std::uint64_t> doomed;
  for (long ix = lo(p_W.x()); ix <= hi(p_W.x()); ++ix)
    for (long iy = lo(p_W.y()); iy <= hi(p_W.y()); ++iy)
      for (long iz = lo(p_W.z()); iz <= hi(p_W.z()); ++iz) {
        const auto bit = buckets_.find(bucketOf(ix, iy, iz));
        if (bit == buckets_.end()) continue;
        doomed.clear();
        for (std::uint64_t pk : bit->second.cells)
          if ((cells_.find(pk)->p_W - p_W).squaredNorm() < r2) doomed.push_back(pk);
        for (std::uint64_t pk : doomed) removed += remove(unpackKey(pk)) ? 1 : 0;
      }
  return removed;
}

void FrontierStore::noteMapChange(const Eigen::Vector3d& p_W) {
  if (inaccessible_.empty()) return;
  // A change in the cluster's cube or in one of the 26 cubes around it counts.
  const long cx = static_cast<long>(std::floor(p_W.x() / cluster_size_m_));
  const long cy = static_cast<long>(std::floor(p_W.y() / cluster_size_m_));
  const long cz = static_cast<long>(std::floor(p_W.z() / cluster_size_m_));
  for (long dx = -1; dx <= 1; ++dx)
    for (long dy = -1; dy <= 1; ++dy)
      for (long dz = -1; dz <= 1; ++dz) {
        const ClusterId id = bucketOf(cx + dx, cy + dy, cz + dz);
        const auto it = inaccessible_.find(id);
        if (it == inaccessible_.end()) continue;
        if (--it->second > 0) continue;
        inaccessible_.erase(it);
        const auto bit = buckets_.find(id);
        if (bit != buckets_.end()) bit->second.info.inaccessible = false;
      }
}

bool FrontierStore::markInaccessible(ClusterId id) {
  const auto bit = buckets_.find(id);
  if (bit == buckets_.end()) return false;
  bit->second.info.inaccessible = true;
  inaccessible_[id] = unmark_after_changes_;
  return true;
}

void FrontierStore::refresh(CellStateReader& reader) {
  const octomap::OcTree& tree = reader.tree();
  for (auto& [id, b] : buckets_) {
    if (!b.dirty) continue;
    b.dirty = false;
    b.info.num_cells = b.cells.size();
    // Centroid of the members' centres, from the exact key sums.
    for (int a = 0; a < 3; ++a)
      b.info.centroid_W[a] = (static_cast<double>(b.sum_key[a]) / static_cast<double>(b.cells.size()) + 0.5) *
                             tree.getResolution();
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
      if (best_nb < std::numeric_limits<double>::infinity()) continue;
    }
    // Ties (common on the grid) go to the least key, x major, not to the hash
    // set's order.
    double best = std::numeric_limits<double>::infinity();
    std::uint64_t best_key = 0;
    for (std::uint64_t pk : b.cells) {
      const Eigen::Vector3d& p = cells_.find(pk)->p_W;
      const double d2 = (p - c).squaredNorm();
      const std::uint64_t xyz = ((pk & 0xFFFFu) << 32) | (((pk >> 16) & 0xFFFFu) << 16) | ((pk >> 32) & 0xFFFFu);
      if (d2 < best || (d2 == best && xyz < best_key)) {
        best = d2;
        best_key = xyz;
        b.info.view_point_W = p;
      }
    }
  }
}

std::vector<FrontierCluster> FrontierStore::clusters() const {
  std::vector<FrontierCluster> out;
  out.reserve(buckets_.size());
  for (const auto& kv : buckets_) out.push_back(kv.second.info);
  // Hash-map order is not stable across runs; ids are.
  std::sort(out.begin(), out.end(),
            [](const FrontierCluster& a, const FrontierCluster& b) { return a.id < b.id; });
  return out;
}

const FrontierCluster* FrontierStore::cluster(ClusterId id) const {
  const auto it = buckets_.find(id);
  return it == buckets_.end() ? nullptr : &it->second.info;
}

}  // namespace mcq::explorer
