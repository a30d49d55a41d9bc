// segmentClear (block copies, probe lines walked one by one, clear blocks
// skipped) against the plain definition: every sample point of every probe,
// step by step, looked up with OcTree::search.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../mapping/synthetic_tube_scan.hpp"
#include "explorer/segment_check.hpp"
#include "mapping/mapper.hpp"

namespace mcq::explorer {
namespace {

bool referenceClear(const octomap::OcTree& t, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const SegmentCheckConfig& cfg) {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ(), w = Eigen::Vector3d::UnitY();
  if (len > 1e-9) {
    const Eigen::Vector3d tn = d / len;
    const Eigen::Vector3d ref = std::abs(tn.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    u = tn.cross(ref).normalized();
    w = tn.cross(u);
  }
  std::vector<Eigen::Vector3d> probes{Eigen::Vector3d::Zero()};
  for (double r : {cfg.vehicle_radius_m, 0.5 * cfg.vehicle_radius_m}) {
    if (r <= 0.0) break;
    for (int k = 0; k < 8; ++k)
      probes.push_back(r * (std::cos(k * M_PI / 4.0) * u + std::sin(k * M_PI / 4.0) * w));
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(len / t.getResolution())));
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector3d c = a + d * (static_cast<double>(s) / steps);
    for (const auto& o : probes) {
      const Eigen::Vector3d p = c + o;
      octomap::OcTreeKey k;
      if (!t.coordToKeyChecked(p.x(), p.y(), p.z(), k)) return false;
      const octomap::OcTreeNode* n = t.search(k);
      if (n == nullptr && !cfg.allow_unknown) return false;
      if (n != nullptr && t.isNodeOccupied(n)) return false;
    }
  }
  return true;
}

TEST(SegmentCheck, EqualsThePlainDefinitionOnRandomSegments) {
  mapping::Mapper::Config mc;
  mc.max_range_m = 12.0;
  mapping::Mapper m(mc);
  mapping::testing::TubeScanConfig sc;
  sc.tube_radius_m = 3.0;
  sc.tube_half_length_m = 30.0;
  sc.azimuth_steps = 720;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d o(1.5 * i, 0.3, 0.1);
    m.insertScan(mapping::testing::tubeScan(o, sc), o);
  }
  // Scattered boulders inside the tube: segments through the free middle hit
  // some and pass others.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-10.0, 14.0), uyz(-2.5, 2.5);
  std::vector<octomap::OcTreeKey> none, rocks;
  for (int i = 0; i < 60; ++i) rocks.push_back(m.tree().coordToKey(ux(rng), uyz(rng), uyz(rng)));
  m.insertCells(none, rocks);
  CellStateReader reader(m.tree());
  std::size_t clear = 0, blocked = 0, wrong = 0;
  for (bool allow_unknown : {true, false})
    for (double radius : {0.0, 0.3, 0.6}) {
      SegmentCheckConfig cfg;
      cfg.allow_unknown = allow_unknown;
      cfg.vehicle_radius_m = radius;
      for (int i = 0; i < 400; ++i) {
        const Eigen::Vector3d a(ux(rng), uyz(rng), uyz(rng)), b(ux(rng), uyz(rng), uyz(rng));
        const bool want = referenceClear(m.tree(), a, b, cfg);
        (want ? clear : blocked)++;
        wrong += segmentClear(reader, a, b, cfg) == want ? 0 : 1;
      }
    }
  EXPECT_GT(clear, 200u);
  EXPECT_GT(blocked, 200u);
  EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace mcq::explorer
