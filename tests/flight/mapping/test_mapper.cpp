#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>

#include <octomap/OcTree.h>

#include "map_core/keys.hpp"
#include "mapping/map_tree.hpp"
#include "mapping/mapper.hpp"
#include "mapping/ray_tracer.hpp"
#include "mapping/scan_bricks.hpp"
#include "mapping/voxel_filter.hpp"
#include "synthetic_tube_scan.hpp"
#include "tree_compare.hpp"

namespace mcq::mapping {
namespace {

octomap::Pointcloud toOctomap(const std::vector<Eigen::Vector3f>& pts) {
  octomap::Pointcloud pc;
  for (const auto& p : pts) pc.push_back(p.x(), p.y(), p.z());
  return pc;
}

// Packed keys of the free cells of finalized bricks.
std::set<std::uint64_t> freeCells(const ScanBricks& bricks) {
  std::set<std::uint64_t> out;
  for (const auto& e : bricks.sorted()) {
    const auto& b = bricks.brick(e.slot);
    for (unsigned bit = 0; bit < ScanBricks::kCells; ++bit)
      if ((b.free[bit >> 6] >> (bit & 63u)) & 1u)
        out.insert(map_core::packKey(map_core::keyFromMorton((e.code << 12) | bit)));
  }
  return out;
}

octomap::point3d toPoint(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

// Short tube and coarse azimuth keep the plain reference call quick.
testing::TubeScanConfig smallScan() {
  testing::TubeScanConfig c;
  c.tube_half_length_m = 15.0;
  c.azimuth_steps = 900;
  return c;
}

TEST(Mapper, AgreesWithPlainInsertPointCloudOnTubeScan) {
  Mapper::Config cfg;
  cfg.max_range_m = 10.0;  // some rays truncated (free only), most hit the wall
  Mapper mapper(cfg);
  octomap::OcTree plain(cfg.resolution_m);
  const Eigen::Vector3d origins[] = {{0.0, 0.0, 0.15}, {1.7, 0.3, -0.2}};
  for (const auto& o : origins) {
    const auto pts = testing::tubeScan(o, smallScan());
    const InsertStats st = mapper.insertScan(pts, o);
    EXPECT_EQ(st.points_in, pts.size());
    EXPECT_GT(st.maxrange_rays, 0u);
    EXPECT_LT(st.end_voxels, pts.size() / 2) << "binning should merge rays";
    plain.insertPointCloud(toOctomap(pts), toPoint(o), cfg.max_range_m);
  }
  const auto agree = testing::compareTrees(mapper.tree(), plain);
  EXPECT_GT(agree.known_either, 20000u);
  RecordProperty("agreement", std::to_string(agree.fraction()));
  EXPECT_GE(agree.fraction(), 0.99) << "differ " << agree.differ << " only fast "
                                    << agree.only_a << " only plain " << agree.only_b;
}

TEST(Mapper, AgreesFromAnOffAxisOrigin) {
  // ray_stop_after_seen = 0: every binned ray walks to the sensor.
  Mapper::Config cfg;
  cfg.max_range_m = 10.0;
  cfg.ray_stop_after_seen = 0;
  Mapper mapper(cfg);
  octomap::OcTree plain(cfg.resolution_m);
  const Eigen::Vector3d o(0.3, -0.4, 0.15);
  const auto pts = testing::tubeScan(o, smallScan());
  mapper.insertScan(pts, o);
  plain.insertPointCloud(toOctomap(pts), toPoint(o), cfg.max_range_m);
  EXPECT_GE(testing::compareTrees(mapper.tree(), plain).fraction(), 0.99);
}

TEST(RayTracer, SameCellsAsComputeRayKeys) {
  octomap::OcTree tree(0.2);
  RayTracer tracer(0.2, 32768u);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-12.0, 12.0);
  octomap::KeyRay ray;
  ScanBricks mine;
  std::size_t mismatched_rays = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d o(u(rng) * 0.1, u(rng) * 0.1, u(rng) * 0.1);
    const Eigen::Vector3d e(u(rng), u(rng), u(rng));
    ASSERT_TRUE(tree.computeRayKeys(toPoint(o), toPoint(e), ray));
    mine.clear();
    RayTraceStats st;
    tracer.trace(o, e, 0, mine, st);
    std::set<std::uint64_t> ref;
    for (const auto& k : ray) ref.insert(map_core::packKey(k));
    mine.finalize();
    const std::set<std::uint64_t> got = freeCells(mine);
    // Float (octomap) and double (ours) may break exact corner ties differently.
    if (ref != got) ++mismatched_rays;
    EXPECT_NEAR(static_cast<double>(got.size()), static_cast<double>(ref.size()), 2.0);
  }
  EXPECT_LE(mismatched_rays, 10u);
}

TEST(Mapper, KnownVolumeCountsEveryKnownCell) {
  Mapper mapper;
  const Eigen::Vector3d o(0.0, 0.0, 0.0);
  mapper.insertScan(testing::tubeScan(o, smallScan()), o);
  std::uint64_t cells = 0;
  const auto& t = mapper.tree();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    cells += 1ull << (3u * (t.getTreeDepth() - it.getDepth()));
  EXPECT_EQ(mapper.knownCellCount(), cells);
  EXPECT_NEAR(mapper.knownVolume_m3(), static_cast<double>(cells) * 0.008, 1e-6);
  // A tube of radius 5 m and 30 m length holds pi*5^2*30 = 2356 m^3 inside.
  EXPECT_GT(mapper.knownVolume_m3(), 50.0);
  EXPECT_LT(mapper.knownVolume_m3(), 2400.0);
}

TEST(Mapper, ChangeDetectionReportsNewCellsThenNothingForARepeatedScan) {
  Mapper::Config cfg;
  cfg.octomap_change_map = true;
  Mapper mapper(cfg);
  const Eigen::Vector3d o(0.0, 0.0, 0.0);
  const auto pts = testing::tubeScan(o, smallScan());
  const InsertStats first = mapper.insertScan(pts, o);
  EXPECT_EQ(mapper.changedCells().size(), first.cells_created);
  EXPECT_EQ(mapper.changedKeys().size(), first.cells_created);
  for (const auto& c : mapper.changedCells()) {
    EXPECT_TRUE(c.newly_known);
    EXPECT_EQ(mapper.changedKeys().count(c.key), 1u);
  }
  mapper.resetChangeDetection();
  EXPECT_TRUE(mapper.changedCells().empty());
  EXPECT_TRUE(mapper.changedKeys().empty());
  const InsertStats second = mapper.insertScan(pts, o);
  EXPECT_EQ(second.cells_created, 0u);
  EXPECT_EQ(mapper.changedCells().size(), 0u) << "same scan: no cell flips";
  EXPECT_EQ(mapper.scanCount(), 2u);
}

TEST(Mapper, AFlippedCellIsReportedOnce) {
  Mapper::Config cfg;
  cfg.prob_hit = 0.9;
  cfg.prob_miss = 0.05;  // one miss outweighs one hit: a single observation flips a cell
  Mapper mapper(cfg);
  const Eigen::Vector3d o(0.1, 0.1, 0.1);
  mapper.insertScan({Eigen::Vector3f(2.1f, 0.1f, 0.1f)}, o);  // (2.1,.1,.1) occupied
  mapper.resetChangeDetection();
  mapper.insertScan({Eigen::Vector3f(4.1f, 0.1f, 0.1f)}, o);  // ray through it: free
  const auto key = mapper.tree().coordToKey(2.1, 0.1, 0.1);
  int listed = 0;
  for (const auto& c : mapper.changedCells())
    if (c.key == key) {
      ++listed;
      EXPECT_FALSE(c.newly_known);
    }
  EXPECT_EQ(listed, 1);
  EXPECT_FALSE(mapper.tree().isNodeOccupied(mapper.tree().search(key)));
  mapper.insertScan({Eigen::Vector3f(2.1f, 0.1f, 0.1f)}, o);  // flips back: still once
  listed = 0;
  for (const auto& c : mapper.changedCells()) listed += (c.key == key);
  EXPECT_EQ(listed, 1);
}

TEST(Mapper, EachLoggedCellCarriesItsStateAfterTheInsertion) {
  // ChangedCell::occupied is the cell's state once the insertion is done (the
  // explorer's reader patches its copies from it instead of searching the tree):
  // through uniform new blocks and scattered new cells (insertCells) and noisy
  // tube scans whose walls flip cells both ways.
  Mapper::Config cfg;
  cfg.max_range_m = 30.0;
  Mapper mapper(cfg);
  const auto& t = mapper.tree();
  std::size_t occupied = 0, free = 0, flipped = 0;
  const auto check = [&] {
    for (const auto& c : mapper.changedCells()) {
      const octomap::OcTreeNode* n = t.search(c.key);
      ASSERT_NE(n, nullptr);
      EXPECT_EQ(c.occupied, t.isNodeOccupied(n));
      (c.occupied ? occupied : free) += 1;
      flipped += !c.newly_known;
    }
    mapper.resetChangeDetection();
  };
  std::vector<octomap::OcTreeKey> box, dots;
  for (int x = 0; x < 16; ++x)
    for (int y = 0; y < 16; ++y)
      for (int z = 0; z < 16; ++z) {
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(32768 + 64 + x),
                                   static_cast<octomap::key_type>(32768 + y), static_cast<octomap::key_type>(32768 + z));
        (((x * 7 + y * 3 + z) % 11 == 0) ? dots : box).push_back(k);
      }
  mapper.insertCells(box, dots);
  check();
  for (int i = 0; i < 6; ++i) {
    testing::TubeScanConfig sc;
    sc.seed = 40 + static_cast<std::uint64_t>(i);
    const Eigen::Vector3d o(0.3 * i, 0.2, 0.1);
    mapper.insertScan(testing::tubeScan(o, sc), o);
    check();
  }
  EXPECT_GT(occupied, 1000u);
  EXPECT_GT(free, 1000u);
  EXPECT_GT(flipped, 100u);
}

TEST(Mapper, MaxRangeRaysClearFreeSpaceButMarkNothingOccupied) {
  Mapper::Config cfg;
  cfg.max_range_m = 5.0;
  Mapper mapper(cfg);
  const Eigen::Vector3d o(0.1, 0.1, 0.1);
  // One point 20 m ahead: the ray is cut at 5 m.
  mapper.insertScan({Eigen::Vector3f(20.1f, 0.1f, 0.1f)}, o);
  const auto& t = mapper.tree();
  const octomap::OcTreeNode* n = t.search(2.5, 0.1, 0.1);
  ASSERT_NE(n, nullptr);
  EXPECT_FALSE(t.isNodeOccupied(n));
  EXPECT_EQ(t.search(6.0, 0.1, 0.1), nullptr);
  EXPECT_EQ(t.search(20.1, 0.1, 0.1), nullptr);
  // And a hit within range is occupied.
  mapper.insertScan({Eigen::Vector3f(0.1f, 3.1f, 0.1f)}, o);
  const octomap::OcTreeNode* hit = t.search(0.1, 3.1, 0.1);
  ASSERT_NE(hit, nullptr);
  EXPECT_TRUE(t.isNodeOccupied(hit));
}

TEST(VoxelFilter, ReplacesEachVoxelByTheCentroidOfItsPoints) {
  // Two clusters of points, each inside one 1 m voxel (away from voxel borders).
  std::vector<Eigen::Vector3f> in = {{0.2f, 0.2f, 0.2f}, {0.4f, 0.2f, 0.2f}, {0.3f, 0.5f, 0.2f},
                                     {5.5f, 5.5f, 5.5f}};
  std::vector<Eigen::Vector3f> out;
  voxelFilter(in, 1.0f, out);
  ASSERT_EQ(out.size(), 2u);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  EXPECT_NEAR(out[0].x(), 0.3f, 1e-5);
  EXPECT_NEAR(out[0].y(), 0.3f, 1e-5);
  EXPECT_NEAR(out[1].z(), 5.5f, 1e-5);
}

TEST(Mapper, OptionalVoxelFilterThinsTheScan) {
  Mapper::Config cfg;
  cfg.max_range_m = 10.0;
  cfg.voxel_filter_size_m = 0.4;
  Mapper mapper(cfg);
  const Eigen::Vector3d o(0.0, 0.0, 0.15);
  const auto pts = testing::tubeScan(o, smallScan());
  const InsertStats st = mapper.insertScan(pts, o);
  EXPECT_LT(st.points_used, pts.size() / 2);
  EXPECT_GT(st.end_voxels, 1000u);
}

TEST(Mapper, RejectsBadConfigNamingTheField) {
  Mapper::Config cfg;
  cfg.resolution_m = -1.0;
  try {
    Mapper m(cfg);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution_m"), std::string::npos);
  }
  cfg = Mapper::Config{};
  cfg.prob_hit = 0.3;
  EXPECT_THROW(Mapper{cfg}, ConfigError);
}

TEST(Mapper, WritesABinaryTreeThatReadsBack) {
  Mapper mapper;
  const Eigen::Vector3d o(0.0, 0.0, 0.0);
  mapper.insertScan(testing::tubeScan(o, smallScan()), o);
  const std::string path = std::string(MCQ_BINARY_DIR) + "/test_mapping_tree.bt";
  ASSERT_TRUE(mapper.writeBinary(path));
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(path));
  EXPECT_DOUBLE_EQ(back.getResolution(), 0.2);
  const auto agree = testing::compareTrees(mapper.tree(), back);
  EXPECT_EQ(agree.same_state, agree.known_either);
  std::remove(path.c_str());
  EXPECT_FALSE(mapper.writeBinary("/nonexistent-dir/x.bt"));
}

TEST(MapTree, BatchUpdateEqualsSequentialUpdateNode) {
  // Random hits and misses, clustered so that pruning and pruned-node expansion occur.
  std::mt19937_64 rng(42);
  MapTree batch(0.2);
  octomap::OcTree seq(0.2);
  batch.enableChangeDetection(true);
  seq.enableChangeDetection(true);
  for (int round = 0; round < 6; ++round) {
    std::vector<std::uint64_t> codes;
    std::set<std::uint64_t> seen;
    std::uniform_int_distribution<int> off(0, 15);
    for (int i = 0; i < 3000; ++i) {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(32768 + off(rng)),
                                 static_cast<octomap::key_type>(32768 + off(rng)),
                                 static_cast<octomap::key_type>(32760 + off(rng)));
      if (!seen.insert(map_core::packKey(k)).second) continue;
      // Mostly free so that blocks saturate and prune, a few hits.
      const bool occupied = (rng() % 10) == 0;
      seq.updateNode(k, occupied, false);
      codes.push_back(map_core::mortonCode(k) | (occupied ? kOccupiedBit : 0u));
    }
    batch.applySortedUpdates(codes);
    ASSERT_EQ(batch.size(), seq.size()) << "round " << round;
    ASSERT_EQ(batch.getNumLeafNodes(), seq.getNumLeafNodes());
    for (auto it = seq.begin_leafs(), end = seq.end_leafs(); it != end; ++it) {
      const octomap::OcTreeNode* n = batch.search(it.getKey(), it.getDepth());
      ASSERT_NE(n, nullptr);
      ASSERT_FLOAT_EQ(n->getLogOdds(), it->getLogOdds());
    }
    ASSERT_EQ(batch.numChangesDetected(), seq.numChangesDetected());
    for (auto it = seq.changedKeysBegin(); it != seq.changedKeysEnd(); ++it) {
      bool found = false;
      for (auto jt = batch.changedKeysBegin(); jt != batch.changedKeysEnd(); ++jt)
        if (jt->first == it->first) found = (jt->second == it->second);
      ASSERT_TRUE(found);
    }
    batch.resetChangeDetection();
    seq.resetChangeDetection();
  }
}

// Every cell of a 16^3 block free, an 8^3 sub-block of another occupied, and scattered
// cells: the batch makes uniform new blocks one pruned leaf directly (fillFresh).
std::vector<std::pair<octomap::OcTreeKey, bool>> blockBatch(std::mt19937_64& rng) {
  std::vector<std::pair<octomap::OcTreeKey, bool>> u;
  for (unsigned x = 0; x < 16; ++x)
    for (unsigned y = 0; y < 16; ++y)
      for (unsigned z = 0; z < 16; ++z) {
        u.push_back({octomap::OcTreeKey(32768 + x, 32768 + y, 32768 + z), false});
        if (x < 8 && y < 8 && z < 8)
          u.push_back({octomap::OcTreeKey(32800 + x, 32768 + y, 32768 + z), true});
      }
  std::uniform_int_distribution<int> off(0, 15);
  std::set<std::uint64_t> seen;
  for (const auto& e : u) seen.insert(map_core::packKey(e.first));
  for (int i = 0; i < 500; ++i) {
    const octomap::OcTreeKey k(static_cast<octomap::key_type>(32784 + off(rng)),
                               static_cast<octomap::key_type>(32768 + off(rng)),
                               static_cast<octomap::key_type>(32768 + off(rng)));
    if (seen.insert(map_core::packKey(k)).second) u.push_back({k, (rng() % 4) == 0});
  }
  return u;
}

void expectSameTree(const MapTree& batch, const octomap::OcTree& seq) {
  ASSERT_EQ(batch.size(), seq.size());
  ASSERT_EQ(batch.getNumLeafNodes(), seq.getNumLeafNodes());
  for (auto it = seq.begin_leafs(), end = seq.end_leafs(); it != end; ++it) {
    const octomap::OcTreeNode* n = batch.search(it.getKey(), it.getDepth());
    ASSERT_NE(n, nullptr);
    ASSERT_FLOAT_EQ(n->getLogOdds(), it->getLogOdds());
  }
}

TEST(MapTree, UniformNewBlocksEqualSequentialUpdateNodeAndLogEveryCell) {
  for (const bool clamp_at_once : {false, true}) {
    SCOPED_TRACE(clamp_at_once ? "one miss reaches the lower clamp" : "default clamping");
    std::mt19937_64 rng(5);
    MapTree batch(0.2, 1000);
    octomap::OcTree seq(0.2);
    if (clamp_at_once) {  // the block's one update lands on the clamp: later misses drop
      batch.setProbMiss(0.05);
      seq.setProbMiss(0.05);
    }
    batch.enableChangeDetection(true);
    seq.enableChangeDetection(true);
    const auto updates = blockBatch(rng);
    std::vector<std::uint64_t> codes;
    for (const auto& [k, occ] : updates) {
      seq.updateNode(k, occ, false);
      codes.push_back(map_core::mortonCode(k) | (occ ? kOccupiedBit : 0u));
    }
    const MapTree::BatchStats st = batch.applySortedUpdates(codes);
    EXPECT_EQ(st.leaves_created, updates.size());
    expectSameTree(batch, seq);
    EXPECT_LT(seq.size(), updates.size() / 4) << "the uniform blocks are pruned leaves";
    // The change log lists every new cell once, as newly known; OctoMap's map too.
    std::set<std::uint64_t> logged;
    for (const ChangedCell& c : batch.changeLog()) {
      EXPECT_TRUE(c.newly_known);
      EXPECT_TRUE(logged.insert(map_core::packKey(c.key)).second) << "listed twice";
    }
    EXPECT_EQ(logged.size(), updates.size());
    for (const auto& [k, occ] : updates) EXPECT_EQ(logged.count(map_core::packKey(k)), 1u);
    EXPECT_EQ(batch.numChangesDetected(), seq.numChangesDetected());
    // The same updates again: with the clamp reached at once, every miss of the
    // uniform free block is dropped as clamped; either way the trees stay equal.
    batch.clearChangeLog();
    for (const auto& [k, occ] : updates) seq.updateNode(k, occ, false);
    const MapTree::BatchStats again = batch.applySortedUpdates(codes);
    if (clamp_at_once) {
      EXPECT_LE(again.leaves_updated + 4096u, updates.size());
    }
    expectSameTree(batch, seq);
  }
}

TEST(Mapper, AUniformNewBlockAtTheClampIsSkippedAsClampedNextTime) {
  // One miss with prob_miss 0.05 lands on the lower clamp: the 16^3 block made one
  // pruned leaf must still enter the clamped-cell bitmaps, cell by cell.
  Mapper::Config cfg;
  cfg.prob_miss = 0.05;
  Mapper m(cfg);
  std::vector<octomap::OcTreeKey> block;
  for (unsigned x = 0; x < 16; ++x)
    for (unsigned y = 0; y < 16; ++y)
      for (unsigned z = 0; z < 16; ++z) block.emplace_back(32768 + x, 32768 + y, 32768 + z);
  const InsertStats first = m.insertCells(block, {});
  EXPECT_EQ(first.cells_created, 4096u);
  EXPECT_EQ(first.changed_cells, 4096u);
  EXPECT_EQ(m.knownCellCount(), 4096u);
  m.resetChangeDetection();
  const InsertStats again = m.insertCells(block, {});
  EXPECT_EQ(again.clamped_skipped, 4096u);
  EXPECT_EQ(again.changed_cells, 0u);
  const octomap::OcTreeNode* n = m.tree().search(octomap::OcTreeKey(32770, 32770, 32770));
  ASSERT_NE(n, nullptr);
  EXPECT_FLOAT_EQ(n->getLogOdds(), m.tree().getClampingThresMinLog());
}

TEST(Mapper, ScatteredNewCellsAtTheClampAreSkippedAsClampedNextTime) {
  // New cells that are not a full uniform block become single leaves under new nodes
  // (MapTree::newLeaves); with prob_miss 0.05 one miss lands on the lower clamp and
  // prob_hit 0.99 one hit on the upper one, so each must enter the clamped-cell
  // bitmaps: the same cells again are all dropped as clamped.
  Mapper::Config cfg;
  cfg.prob_miss = 0.05;
  cfg.prob_hit = 0.99;
  Mapper m(cfg);
  std::vector<octomap::OcTreeKey> free_cells, occupied_cells;
  for (unsigned i = 0; i < 200; ++i) {
    const auto x = static_cast<octomap::key_type>(32768 + (i * 7) % 61);
    const auto y = static_cast<octomap::key_type>(32768 + (i * 13) % 37);
    const auto z = static_cast<octomap::key_type>(32768 + (i * 3) % 11);
    (i % 3 == 0 ? occupied_cells : free_cells).emplace_back(x, y, z);
  }
  const InsertStats first = m.insertCells(free_cells, occupied_cells);
  EXPECT_EQ(first.cells_created, free_cells.size() + occupied_cells.size());
  m.resetChangeDetection();
  const InsertStats again = m.insertCells(free_cells, occupied_cells);
  EXPECT_EQ(again.clamped_skipped, free_cells.size() + occupied_cells.size());
  EXPECT_EQ(again.changed_cells, 0u);
  const octomap::OcTreeNode* f = m.tree().search(free_cells.front());
  const octomap::OcTreeNode* o = m.tree().search(occupied_cells.front());
  ASSERT_NE(f, nullptr);
  ASSERT_NE(o, nullptr);
  EXPECT_FLOAT_EQ(f->getLogOdds(), m.tree().getClampingThresMinLog());
  EXPECT_FLOAT_EQ(o->getLogOdds(), m.tree().getClampingThresMaxLog());
}

TEST(MapTree, ClampedCellsSkippedByTheBatchStillEqualSequentialUpdateNode) {
  // A block is hit until clamped occupied, then missed until clamped free, then hit
  // again: every clamp transition of the skip bitmaps, against updateNode.
  MapTree batch(0.2);
  octomap::OcTree seq(0.2);
  std::vector<octomap::OcTreeKey> block, ring;
  for (unsigned i = 0; i < 6; ++i)
    for (unsigned j = 0; j < 6; ++j) {
      block.emplace_back(32766 + i, 32766 + j, 32768);
      ring.emplace_back(32766 + i, 32766 + j, 32769);  // always free: clamps and prunes
    }
  std::size_t skipped_total = 0;
  for (int round = 0; round < 24; ++round) {
    const bool hit = round < 8 || round >= 16;
    std::vector<std::uint64_t> codes;
    for (const auto& k : block) {
      seq.updateNode(k, hit, false);
      codes.push_back(map_core::mortonCode(k) | (hit ? kOccupiedBit : 0u));
    }
    for (const auto& k : ring) {
      seq.updateNode(k, false, false);
      codes.push_back(map_core::mortonCode(k));
    }
    const MapTree::BatchStats st = batch.applySortedUpdates(codes);
    if (round > 10) {
      EXPECT_LT(st.leaves_updated, codes.size()) << "round " << round;
    }
    skipped_total += codes.size() - st.leaves_updated;
    ASSERT_EQ(batch.size(), seq.size()) << "round " << round;
    for (auto it = seq.begin_leafs(), end = seq.end_leafs(); it != end; ++it) {
      const octomap::OcTreeNode* n = batch.search(it.getKey(), it.getDepth());
      ASSERT_NE(n, nullptr);
      ASSERT_FLOAT_EQ(n->getLogOdds(), it->getLogOdds()) << "round " << round;
    }
  }
  EXPECT_GT(skipped_total, 0u);
}

TEST(Mapper, RepeatedScansSkipClampedCellsAndStillAgreeWithThePlainCall) {
  Mapper::Config cfg;
  cfg.max_range_m = 10.0;
  Mapper mapper(cfg);
  octomap::OcTree plain(cfg.resolution_m);
  InsertStats last;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d o(0.1 * i, 0.05 * i, 0.15);
    const auto pts = testing::tubeScan(o, smallScan());
    last = mapper.insertScan(pts, o);
    plain.insertPointCloud(toOctomap(pts), toPoint(o), cfg.max_range_m);
  }
  EXPECT_GT(last.clamped_skipped, last.free_cells / 2) << "most cells are clamped by now";
  EXPECT_GE(testing::compareTrees(mapper.tree(), plain).fraction(), 0.99);
  std::uint64_t cells = 0;
  const auto& t = mapper.tree();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    cells += 1ull << (3u * (t.getTreeDepth() - it.getDepth()));
  EXPECT_EQ(mapper.knownCellCount(), cells);
}

TEST(Mapper, ATruncatedRayEndingAloneInABlockMakesNothingThereKnown) {
  // The ray's last cell (x in [3.2, 3.4), the first cell of a 16^3 block) is its end,
  // which is not cleared: the block must stay unknown, not become one free leaf.
  Mapper::Config cfg;
  cfg.max_range_m = 3.25;
  Mapper mapper(cfg);
  const Eigen::Vector3d o(0.1, 0.1, 0.1);
  mapper.insertScan({Eigen::Vector3f(20.1f, 0.1f, 0.1f)}, o);
  const auto& t = mapper.tree();
  EXPECT_EQ(t.search(3.3, 0.1, 0.1), nullptr);
  EXPECT_EQ(t.search(5.0, 1.0, 1.0), nullptr);
  ASSERT_NE(t.search(3.1, 0.1, 0.1), nullptr);
  EXPECT_EQ(mapper.knownCellCount(), 16u);  // x cells 0.0 .. 3.2
}

}  // namespace
}  // namespace mcq::mapping
