// Saving the map must not change it (else same-seed runs differ in D and I).
// The flight process writes map.bt every 60 s of simulated time and on a
// ground map request, from the control thread while the exploration worker is
// idle. OctoMap's writeBinary() first converts the tree to maximum likelihood
// (every log-odds to a clamping bound) and prunes it. Whether that happened
// before or after the pending scan's insertion depended on which thread got the
// worker's lock first, so later occupancy flips, changed cells and the sizes of
// D and I differed between same-seed runs. These tests fail if a write touches
// the tree.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "../mapping/synthetic_tube_scan.hpp"
#include "explorer/explorer.hpp"
#include "mapping/mapper.hpp"

namespace mcq::explorer {
namespace {

struct Leaf {
  octomap::OcTreeKey key;
  unsigned depth;
  float log_odds;
  bool operator==(const Leaf& o) const {
    return key == o.key && depth == o.depth && log_odds == o.log_odds;
  }
};

std::vector<Leaf> leaves(const octomap::OcTree& t) {
  std::vector<Leaf> out;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    out.push_back(Leaf{it.getKey(), it.getDepth(), it->getLogOdds()});
  return out;
}

mapping::testing::TubeScanConfig scanConfig(std::uint64_t seed) {
  mapping::testing::TubeScanConfig sc;
  sc.tube_radius_m = 2.5;
  sc.tube_half_length_m = 30.0;
  sc.azimuth_steps = 720;
  sc.range_noise_m = 0.05;  // enough noise that wall cells are hit, then missed
  sc.seed = seed;
  return sc;
}

std::string tmpPath(const char* name) { return std::string(MCQ_BINARY_DIR) + "/" + name; }

TEST(MapWrite, WritingTheMapLeavesEveryLeafUnchanged) {
  mapping::Mapper::Config mc;
  mc.max_range_m = 8.0;
  mapping::Mapper m(mc);
  const Eigen::Vector3d o(0.0, 0.2, 0.0);
  m.insertScan(mapping::testing::tubeScan(o, scanConfig(1)), o);
  const auto before = leaves(m.tree());
  const std::size_t nodes_before = m.tree().size();
  // One scan leaves log-odds strictly inside the clamping bounds: a maximum-
  // likelihood conversion would move them.
  ASSERT_GT(before.size(), 1000u);
  const std::string path = tmpPath("test_map_write_leaves.bt");
  ASSERT_TRUE(m.writeBinary(path));
  EXPECT_EQ(m.tree().size(), nodes_before);
  const auto after = leaves(m.tree());
  ASSERT_EQ(after.size(), before.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < before.size(); ++i) differ += before[i] == after[i] ? 0 : 1;
  EXPECT_EQ(differ, 0u) << "leaves changed by writing the map";
  // The file still holds the map's occupancy.
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(path));
  std::size_t disagree = 0, known = 0;
  for (auto it = m.tree().begin_leafs(), end = m.tree().end_leafs(); it != end; ++it) {
    ++known;
    const octomap::OcTreeNode* n = back.search(it.getKey(), it.getDepth());
    if (n == nullptr || back.isNodeOccupied(n) != m.tree().isNodeOccupied(*it)) ++disagree;
  }
  EXPECT_GT(known, 1000u);
  EXPECT_EQ(disagree, 0u);
  std::remove(path.c_str());
}

TEST(MapWrite, SavingBetweenScansGivesTheSameFrontiersAndDI) {
  mapping::Mapper::Config mc;
  mc.max_range_m = 8.0;
  mapping::Mapper plain(mc), saved(mc);
  Explorer ep, es;
  const std::string path = tmpPath("test_map_write_scans.bt");
  std::size_t flips = 0;
  for (int i = 0; i < 12; ++i) {
    const double x = 0.3 * i;
    const Eigen::Vector3d o(x, 0.2 * std::sin(i), 0.1 * std::cos(i));
    const auto pts = mapping::testing::tubeScan(o, scanConfig(100 + static_cast<std::uint64_t>(i)));
    plain.insertScan(pts, o);
    saved.insertScan(pts, o);
    for (const auto& c : plain.changedCells()) flips += c.newly_known ? 0 : 1;
    const auto rp = ep.update(plain, o, Eigen::Vector3d::UnitX(), x);
    const auto rs = es.update(saved, o, Eigen::Vector3d::UnitX(), x);
    EXPECT_EQ(rp.changed_cells, rs.changed_cells) << "scan " << i;
    EXPECT_EQ(rp.num_frontier_cells, rs.num_frontier_cells) << "scan " << i;
    EXPECT_EQ(rp.num_clusters, rs.num_clusters) << "scan " << i;
    EXPECT_EQ(rp.num_direct, rs.num_direct) << "scan " << i;
    EXPECT_EQ(rp.num_indirect, rs.num_indirect) << "scan " << i;
    plain.resetChangeDetection();
    saved.resetChangeDetection();
    // As the flight process does between two scans.
    ASSERT_TRUE(saved.writeBinary(path));
  }
  // The comparison means something only if cells flipped along the way.
  EXPECT_GT(flips, 0u);
  EXPECT_TRUE(leaves(plain.tree()) == leaves(saved.tree()));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mcq::explorer
