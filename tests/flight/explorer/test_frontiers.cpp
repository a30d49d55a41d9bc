// Alg. 1 on hand-built maps with counted answers, incremental against brute force.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <tuple>

#include "../mapping/synthetic_tube_scan.hpp"
#include "explorer/explorer.hpp"
#include "map_builder.hpp"

namespace mcq::explorer {
namespace {

using testing::addBox;
using testing::addWalls;
using testing::CellBox;

const Eigen::Vector3d kFarAway(100.0, 100.0, 100.0);

Explorer::Config detectorOnly(int n, bool use26, double r = 0.0) {
  Explorer::Config c;
  c.detector.min_unknown_neighbours = n;
  c.detector.use_26_neighbourhood = use26;
  c.detector.known_radius_m = r;
  return c;
}

std::size_t frontiersOfBox(int n, bool use26) {
  mapping::Mapper m;
  std::vector<octomap::OcTreeKey> free, occ;
  addBox(free, {0, 9, 0, 9, 0, 9});  // 10^3 free cells, all else unknown
  m.insertCells(free, occ);
  Explorer e(detectorOnly(n, use26));
  return e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 0.0).num_frontier_cells;
}

TEST(FrontierDetection, FreeBoxCountsMatchTheNeighbourhoodArithmetic) {
  // A free 10^3 box in unknown space: 10^3 - 8^3 = 488 boundary cells; a face cell
  // has 9 (26-nbhd) / 1 (6-nbhd) unknown neighbours, an edge cell 15 / 2, a corner
  // 19 / 3. Edges and corners: 12*8 + 8 = 104.
  EXPECT_EQ(frontiersOfBox(1, true), 488u);
  EXPECT_EQ(frontiersOfBox(9, true), 488u);
  EXPECT_EQ(frontiersOfBox(10, true), 104u);
  EXPECT_EQ(frontiersOfBox(19, true), 8u);
  EXPECT_EQ(frontiersOfBox(20, true), 0u);
  EXPECT_EQ(frontiersOfBox(1, false), 488u);
  EXPECT_EQ(frontiersOfBox(2, false), 104u);
  EXPECT_EQ(frontiersOfBox(3, false), 8u);
}

TEST(FrontierDetection, AnOccupiedNeighbourRejectsTheCell) {
  mapping::Mapper m;
  std::vector<octomap::OcTreeKey> free, occ;
  addBox(free, {0, 9, 0, 9, 0, 9});
  addBox(occ, {-1, -1, -1, 10, -1, 10});  // a wall against the -x face
  m.insertCells(free, occ);
  Explorer e(detectorOnly(1, true));
  // The 100 cells of the x = 0 layer touch the wall; the other 388 remain.
  EXPECT_EQ(e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 0.0).num_frontier_cells, 388u);
}

TEST(FrontierDetection, CellsWithinRadiusROfTheVehicleAreNotFrontiers) {
  mapping::Mapper m;
  std::vector<octomap::OcTreeKey> free, occ;
  addBox(free, {0, 9, 0, 9, 0, 9});
  m.insertCells(free, occ);
  const double r = 0.9;
  const Eigen::Vector3d p(0.0, 0.0, 0.0);  // at the box corner
  Explorer e(detectorOnly(1, true, r));
  const auto res = e.update(m, p, Eigen::Vector3d::UnitX(), 0.0);
  // Count the boundary cells at least r from p.
  std::size_t expected = 0;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      for (int z = 0; z < 10; ++z) {
        const bool boundary = x == 0 || y == 0 || z == 0 || x == 9 || y == 9 || z == 9;
        if (boundary && (testing::cellCentre(x, y, z) - p).norm() >= r) ++expected;
      }
  EXPECT_LT(expected, 488u);
  EXPECT_EQ(res.num_frontier_cells, expected);
}

TEST(FrontierDetection, IncrementalGrowthEqualsOneShotDetection) {
  // The box arrives in two halves: the first half's +x face stops being frontier.
  mapping::Mapper m;
  Explorer e(detectorOnly(1, true));
  std::vector<octomap::OcTreeKey> a, b, none;
  addBox(a, {0, 4, 0, 9, 0, 9});
  addBox(b, {5, 9, 0, 9, 0, 9});
  m.insertCells(a, none);
  EXPECT_EQ(e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 0.0).num_frontier_cells,
            5u * 100u - 3u * 64u);  // 5x10x10 box: 500 - 3*8*8 interior
  m.resetChangeDetection();
  m.insertCells(b, none);
  const auto r = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 1.0);
  EXPECT_EQ(r.num_frontier_cells, 488u);
  EXPECT_GT(r.frontiers_removed, 0u);
  // Only the changed half and its neighbours were examined, not the whole map.
  EXPECT_LE(r.cells_examined, 500u + 100u);
  // A second update without a new scan does not re-examine anything.
  EXPECT_EQ(e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 1.1).cells_examined, 0u);
}

TEST(FrontierDetection, WithoutAResetOnlyNewChangesAreProcessed) {
  // Same map built as in IncrementalGrowthEqualsOneShotDetection, but the caller
  // forgets mapper.resetChangeDetection() between the two halves.
  mapping::Mapper m;
  Explorer e(detectorOnly(1, true));
  std::vector<octomap::OcTreeKey> a, b, none;
  addBox(a, {0, 4, 0, 9, 0, 9});
  addBox(b, {5, 9, 0, 9, 0, 9});
  m.insertCells(a, none);
  e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 0.0);
  m.insertCells(b, none);
  const auto r = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 1.0);
  EXPECT_EQ(r.changed_cells, 500u);
  EXPECT_EQ(r.num_frontier_cells, 488u);
}

TEST(FrontierDetection, LeftoversStayAndRedetectedCellsMergeWithoutDuplicates) {
  mapping::Mapper::Config mc;
  mc.prob_hit = 0.97;
  mc.prob_miss = 0.05;  // single observations flip cells (after clamping)
  mapping::Mapper m(mc);
  Explorer e(detectorOnly(1, true));
  std::vector<octomap::OcTreeKey> free, occ, none;
  addBox(free, {0, 9, 0, 9, 0, 9});
  m.insertCells(free, none);
  const auto first = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 0.0);
  ASSERT_EQ(first.num_frontier_cells, 488u);
  const std::size_t clusters_before = first.num_clusters;
  // A far-away change leaves the box's frontiers as leftovers.
  m.resetChangeDetection();
  std::vector<octomap::OcTreeKey> far;
  addBox(far, {200, 201, 0, 1, 0, 1});
  m.insertCells(far, none);
  const auto second = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 1.0);
  EXPECT_EQ(second.num_frontier_cells, 488u + 8u);  // 2x2x2 all boundary
  EXPECT_EQ(second.num_clusters, clusters_before + 1);
  // A cell on the box face turns occupied then free again: its neighbours (stored
  // frontiers) are examined again and re-detected, and merge back: same count.
  m.resetChangeDetection();
  occ.push_back(testing::cellKey(4, 4, 9));
  m.insertCells(none, occ);
  const auto third = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 2.0);
  EXPECT_LT(third.num_frontier_cells, second.num_frontier_cells);
  m.resetChangeDetection();
  m.insertCells(occ, none);  // the same cell seen free again
  const auto fourth = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), 3.0);
  EXPECT_EQ(fourth.num_frontier_cells, second.num_frontier_cells);
  EXPECT_EQ(fourth.num_clusters, second.num_clusters);
}

// Brute-force Alg. 1 over every known cell of the tree.
std::set<std::uint64_t> bruteForceFrontiers(const octomap::OcTree& t, int n) {
  std::set<std::uint64_t> out;
  CellStateReader reader(t);
  FrontierDetectorConfig cfg;
  cfg.min_unknown_neighbours = n;
  cfg.known_radius_m = 0.0;
  const auto offsets = neighbourOffsets(true);
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    const int span = 1 << (t.getTreeDepth() - it.getDepth());
    const octomap::OcTreeKey base = it.getIndexKey();
    for (int dx = 0; dx < span; ++dx)
      for (int dy = 0; dy < span; ++dy)
        for (int dz = 0; dz < span; ++dz) {
          const octomap::OcTreeKey k(static_cast<octomap::key_type>(base[0] + dx),
                                     static_cast<octomap::key_type>(base[1] + dy),
                                     static_cast<octomap::key_type>(base[2] + dz));
          if (isFrontierCell(reader, k, kFarAway, cfg, offsets))
            out.insert(static_cast<std::uint64_t>(k[0]) | (static_cast<std::uint64_t>(k[1]) << 16) |
                       (static_cast<std::uint64_t>(k[2]) << 32));
        }
  }
  return out;
}

TEST(FrontierDetection, IncrementalStoreEqualsBruteForceAfterTubeScans) {
  mapping::Mapper::Config mc;
  mc.max_range_m = 8.0;
  mapping::Mapper m(mc);
  Explorer e(detectorOnly(2, true));
  mapping::testing::TubeScanConfig sc;
  sc.tube_radius_m = 2.5;
  sc.tube_half_length_m = 30.0;
  sc.azimuth_steps = 360;
  ExplorationResult r;
  for (double x : {0.0, 1.5, 3.0}) {
    const Eigen::Vector3d o(x, 0.2, 0.0);
    m.insertScan(mapping::testing::tubeScan(o, sc), o);
    r = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), x);
    m.resetChangeDetection();
  }
  const auto expected = bruteForceFrontiers(m.tree(), 2);
  ASSERT_GT(expected.size(), 100u);
  EXPECT_EQ(r.num_frontier_cells, expected.size());
  std::size_t missing = 0;
  for (std::uint64_t pk : expected) {
    const octomap::OcTreeKey k(static_cast<octomap::key_type>(pk & 0xFFFF),
                               static_cast<octomap::key_type>((pk >> 16) & 0xFFFF),
                               static_cast<octomap::key_type>((pk >> 32) & 0xFFFF));
    missing += e.store().contains(k) ? 0 : 1;
  }
  EXPECT_EQ(missing, 0u);
}

// The reader's cached blocks (kept across updates and patched from the change
// log) against plain OcTree::search, on every known cell and its neighbours.
CellState searchState(const octomap::OcTree& t, const octomap::OcTreeKey& k) {
  const octomap::OcTreeNode* n = t.search(k);
  if (n == nullptr) return CellState::Unknown;
  return t.isNodeOccupied(n) ? CellState::Occupied : CellState::Free;
}

mapping::testing::TubeScanConfig noisyScan(int i) {
  mapping::testing::TubeScanConfig sc;
  sc.tube_radius_m = 2.5;
  sc.tube_half_length_m = 30.0;
  sc.azimuth_steps = 360;
  sc.range_noise_m = 0.05;  // fresh noise each scan: cells flip
  sc.seed = 200 + static_cast<std::uint64_t>(i);
  return sc;
}

TEST(CellStateReader, NeighbourhoodsEqualTreeSearch) {
  mapping::Mapper::Config mc;
  mc.max_range_m = 8.0;
  mapping::Mapper m(mc);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d o(0.4 * i, 0.1 * i, 0.0);
    m.insertScan(mapping::testing::tubeScan(o, noisyScan(i)), o);
  }
  CellStateReader reader(m.tree());
  std::size_t cells = 0, wrong = 0;
  CellState nb[27];
  for (auto it = m.tree().begin_leafs(), end = m.tree().end_leafs(); it != end; ++it) {
    if (it.getDepth() != m.tree().getTreeDepth()) continue;
    const octomap::OcTreeKey k = it.getKey();
    reader.neighbourhood(k, nb);
    for (int i = 0; i < 27; ++i) {
      const octomap::OcTreeKey q(static_cast<octomap::key_type>(k[0] + i / 9 - 1),
                                 static_cast<octomap::key_type>(k[1] + (i / 3) % 3 - 1),
                                 static_cast<octomap::key_type>(k[2] + i % 3 - 1));
      wrong += nb[i] == searchState(m.tree(), q) ? 0 : 1;
      wrong += reader.state(q) == searchState(m.tree(), q) ? 0 : 1;
      ++cells;
    }
  }
  EXPECT_GT(cells, 100000u);
  EXPECT_EQ(wrong, 0u);
}

// The incremental store against brute force after flight-like scans with cell
// flips, for two ways a caller can drive it: update and reset every scan (the
// reader keeps its cache and patches it from the change log), and two scans
// between updates (the reader must start afresh). Updating without resets is
// not exact (the mapper does not list again a cell that flips back before a
// reset; docs/explorer.md).
TEST(FrontierDetection, IncrementalStoreEqualsBruteForceWithResetOrSkippedUpdates) {
  for (int pattern : {0, 2}) {
    mapping::Mapper::Config mc;
    mc.max_range_m = 8.0;
    mapping::Mapper m(mc);
    Explorer e(detectorOnly(2, true));
    ExplorationResult r;
    std::size_t flips = 0;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d o(0.3 * i, 0.2 * std::sin(i), 0.1 * std::cos(i));
      m.insertScan(mapping::testing::tubeScan(o, noisyScan(i)), o);
      for (const auto& c : m.changedCells()) flips += c.newly_known ? 0 : 1;
      if (pattern == 2 && i % 2 == 0 && i != 7) continue;  // skip an update, not a reset
      r = e.update(m, kFarAway, Eigen::Vector3d::UnitX(), i);
      if (pattern != 1) m.resetChangeDetection();
    }
    const auto expected = bruteForceFrontiers(m.tree(), 2);
    ASSERT_GT(expected.size(), 100u) << "pattern " << pattern;
    EXPECT_GT(flips, 0u);
    EXPECT_EQ(r.num_frontier_cells, expected.size()) << "pattern " << pattern;
    std::size_t missing = 0;
    for (std::uint64_t pk : expected) {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(pk & 0xFFFF),
                                 static_cast<octomap::key_type>((pk >> 16) & 0xFFFF),
                                 static_cast<octomap::key_type>((pk >> 32) & 0xFFFF));
      missing += e.store().contains(k) ? 0 : 1;
    }
    EXPECT_EQ(missing, 0u) << "pattern " << pattern;
  }
}

// The reader holds at most kMaxBlocks blocks and then starts afresh; a
// neighbourhood spanning 8 blocks must not lose the ones it already holds.
TEST(CellStateReader, CacheBoundKeepsStatesRight) {
  mapping::Mapper m;
  std::vector<octomap::OcTreeKey> free, occ;
  constexpr int kSide = 34;  // 34^3 = 39,304 blocks > kMaxBlocks
  for (int bx = 0; bx < kSide; ++bx)
    for (int by = 0; by < kSide; ++by)
      for (int bz = 0; bz < kSide; ++bz) {
        if ((bx + by + bz) % 5 != 0) continue;
        auto& out = (bx + by) % 2 ? free : occ;
        out.push_back(testing::cellKey(8 * bx, 8 * by, 8 * bz));
        out.push_back(testing::cellKey(8 * bx - 1, 8 * by - 1, 8 * bz - 1));
      }
  m.insertCells(free, occ);
  CellStateReader reader(m.tree());
  CellState nb[27];
  std::size_t wrong = 0, known = 0;
  for (int bx = 0; bx < kSide; ++bx)
    for (int by = 0; by < kSide; ++by)
      for (int bz = 0; bz < kSide; ++bz) {
        const octomap::OcTreeKey k = testing::cellKey(8 * bx, 8 * by, 8 * bz);  // a block corner
        reader.neighbourhood(k, nb);
        for (int i = 0; i < 27; ++i) {
          const octomap::OcTreeKey q(static_cast<octomap::key_type>(k[0] + i / 9 - 1),
                                     static_cast<octomap::key_type>(k[1] + (i / 3) % 3 - 1),
                                     static_cast<octomap::key_type>(k[2] + i % 3 - 1));
          const CellState want = searchState(m.tree(), q);
          wrong += nb[i] == want ? 0 : 1;
          known += want == CellState::Unknown ? 0 : 1;
        }
      }
  EXPECT_GT(reader.blocksFilled(), CellStateReader::kMaxBlocks);
  EXPECT_LE(reader.blocksCached(), CellStateReader::kMaxBlocks);
  EXPECT_EQ(known, free.size() + occ.size());  // each cell is in one corner's 3x3x3
  EXPECT_EQ(wrong, 0u);
}

// The store's per-block layout against a plain set: membership, counts, the
// 3x3x3 view a changed cell gets, and the known-sphere removal, for cells
// scattered across block borders.
TEST(FrontierStore, BlockLayoutAgreesWithAPlainSet) {
  FrontierStore store(2.0, 10);
  store.setResolution(0.2);
  std::map<std::tuple<int, int, int>, int> plain;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> coord(-12, 12), count(1, 26);
  for (int step = 0; step < 4000; ++step) {
    const int x = coord(rng), y = coord(rng), z = coord(rng);
    const auto k = testing::cellKey(x, y, z);
    if (step % 3 == 2) {
      EXPECT_EQ(store.remove(k), plain.erase({x, y, z}) == 1);
    } else {
      const int c = count(rng);
      EXPECT_EQ(store.add(k, c), plain.count({x, y, z}) == 0);
      plain[{x, y, z}] = c;
    }
  }
  ASSERT_GT(plain.size(), 500u);
  EXPECT_EQ(store.numCells(), plain.size());
  std::size_t wrong = 0;
  std::int8_t* around[27];
  for (int x = -13; x <= 13; ++x)
    for (int y = -13; y <= 13; ++y)
      for (int z = -13; z <= 13; ++z) {
        const auto k = testing::cellKey(x, y, z);
        const auto it = plain.find({x, y, z});
        const std::int8_t* c = store.unknownNeighbours(k);
        wrong += (it == plain.end()) != (c == nullptr) ? 1 : 0;
        if (c && *c != it->second) ++wrong;
        const bool any = store.storedNeighbourhood(k, around);
        bool any_plain = false;
        for (int i = 0; i < 27; ++i) {
          const auto q = plain.find({x + i / 9 - 1, y + (i / 3) % 3 - 1, z + i % 3 - 1});
          any_plain = any_plain || q != plain.end();
          if (!any) continue;
          wrong += (q == plain.end()) != (around[i] == nullptr) ? 1 : 0;
          if (around[i] && *around[i] != q->second) ++wrong;
        }
        wrong += any == any_plain ? 0 : 1;
      }
  EXPECT_EQ(wrong, 0u);
  // The sphere: every stored centre closer than 1.1 m to p goes, nothing else.
  const Eigen::Vector3d p(0.05, -0.3, 0.4);
  std::size_t inside = 0;
  for (const auto& [xyz, c] : plain) {
    const auto [x, y, z] = xyz;
    inside += (testing::cellCentre(x, y, z) - p).squaredNorm() < 1.1 * 1.1 ? 1 : 0;
  }
  ASSERT_GT(inside, 10u);
  EXPECT_EQ(store.removeWithin(p, 1.1), inside);
  EXPECT_EQ(store.numCells(), plain.size() - inside);
}

// A cluster whose centroid has no free cell near it takes the member nearest
// the centroid as its view point; equal distances go to the least key.
TEST(FrontierStore, ViewPointFallbackTakesTheNearestMemberLeastKeyOnTies) {
  octomap::OcTree empty(0.2);  // all unknown: the centroid's neighbourhood has no free cell
  CellStateReader reader(empty);
  FrontierStore store(2.0, 10);
  store.setResolution(0.2);
  store.add(testing::cellKey(7, 1, 1), 9);
  store.add(testing::cellKey(1, 1, 1), 9);  // same cube (cells 0-9), 1.2 m apart
  store.refresh(reader);
  ASSERT_EQ(store.clusters().size(), 1u);
  FrontierCluster c = store.clusters()[0];
  EXPECT_EQ(c.num_cells, 2u);
  EXPECT_NEAR((c.centroid_W - testing::cellCentre(4, 1, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.view_point_W - testing::cellCentre(1, 1, 1)).norm(), 0.0, 1e-12);
  store.remove(testing::cellKey(1, 1, 1));
  store.refresh(reader);
  c = store.clusters()[0];
  EXPECT_NEAR((c.view_point_W - testing::cellCentre(7, 1, 1)).norm(), 0.0, 1e-12);
  store.remove(testing::cellKey(7, 1, 1));
  EXPECT_EQ(store.numClusters(), 0u);
}

TEST(FrontierDetection, BadConfigIsRejectedByName) {
  Explorer::Config c;
  c.detector.min_unknown_neighbours = 7;
  c.detector.use_26_neighbourhood = false;
  try {
    Explorer e(c);
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("min_unknown_neighbours"), std::string::npos);
  }
  Explorer::Config d;
  d.cluster_size_m = 0.0;
  EXPECT_THROW(Explorer{d}, ConfigError);
}

}  // namespace
}  // namespace mcq::explorer
