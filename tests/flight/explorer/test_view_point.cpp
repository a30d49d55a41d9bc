// View points with the vehicle's clearance (explorer/view_point.hpp), on a
// hand-built corridor whose ceiling has a hole of unknown cells: the frontier
// cells under it cluster at the ceiling, so the centroid cell is a few tenths
// of a metre from the ceiling's occupied cells. Without the clearance that view
// point fails the D set's own segment check (its 0.6 m probes reach the ceiling):
// the cluster straight ahead is not directly accessible, D is empty and the
// vehicle re-positions at a dead end that is none; and D*+ can only aim at a
// cell it snaps up to 2 m away, where the vehicle may never come within the
// known radius of the cluster (the straight tube's dithering under the ceiling).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "explorer/explorer.hpp"
#include "explorer/view_point.hpp"
#include "map_builder.hpp"

namespace mcq::explorer {
namespace {

using testing::addBox;
using testing::addWalls;
using testing::cellKey;
using testing::CellBox;

// Corridor x in [0, 10) m, y in [-1.4, 1.6), z in [0, 3), walled all round
// except the ceiling over x in [4, 6), y in [-0.4, 0.6): there the cells above
// the corridor are unknown, so the top layer (z = 2.9 m) under the hole is
// frontier (away from the hole's rim, next to the ceiling cells).
const CellBox kCorridor{0, 49, -7, 7, 0, 14};
const CellBox kHole{20, 29, -2, 2, 15, 15};
const Eigen::Vector3d kVehicle(1.1, 0.1, 1.5);

std::vector<octomap::OcTreeKey> buildMap(mapping::Mapper& m) {
  std::vector<octomap::OcTreeKey> free, walls, occ;
  addBox(free, kCorridor);
  const bool closed[6] = {false, false, false, false, false, false};
  addWalls(walls, kCorridor, closed);
  for (const auto& k : walls) {
    const int x = k[0] - 32768, y = k[1] - 32768, z = k[2] - 32768;
    if (x >= kHole.x0 && x <= kHole.x1 && y >= kHole.y0 && y <= kHole.y1 && z == kHole.z0) continue;
    occ.push_back(k);
  }
  m.insertCells(free, occ);
  return occ;
}

double clearanceOf(const Eigen::Vector3d& p, const std::vector<octomap::OcTreeKey>& occ) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& k : occ) {
    const Eigen::Vector3d c((k[0] - 32768 + 0.5) * 0.2, (k[1] - 32768 + 0.5) * 0.2, (k[2] - 32768 + 0.5) * 0.2);
    best = std::min(best, (c - p).norm());
  }
  return best;
}

Explorer::Config config(double clearance_m) {
  Explorer::Config c;  // n = 3, r = 2 m, theta = 90 deg, h_r = 1.5 m, segment probes 0.6 m
  c.view_point_clearance_m = clearance_m;
  return c;
}

struct Flight {
  ExplorationResult r;
  std::vector<ClassifiedCluster> hole;  // the clusters under the hole
};

Flight fly(double clearance_m, std::vector<octomap::OcTreeKey>* occ_out = nullptr) {
  mapping::Mapper m;
  const auto occ = buildMap(m);
  if (occ_out) *occ_out = occ;
  Explorer e(config(clearance_m));
  Flight run;
  run.r = e.update(m, kVehicle, Eigen::Vector3d::UnitX(), 0.0);
  for (const auto& c : e.classified())
    if (c.cluster.centroid_W.z() > 2.5) run.hole.push_back(c);
  return run;
}

TEST(ViewPoint, CentroidCellUnderACeilingHoleIsTooCloseToTheCeiling) {
  // Without the clearance (the rule before): the view points sit at the ceiling
  // and the D set's segment check refuses them: no D, a dead end.
  std::vector<octomap::OcTreeKey> occ;
  const Flight run = fly(0.0, &occ);
  ASSERT_EQ(run.hole.size(), 2u);
  for (const auto& c : run.hole) {
    EXPECT_NEAR(c.cluster.view_point_W.z(), 2.9, 1e-6);
    EXPECT_LT(clearanceOf(c.cluster.view_point_W, occ), 1.1);
    EXPECT_FALSE(c.direct);
  }
  EXPECT_EQ(run.r.num_direct, 0u);
  EXPECT_EQ(run.r.kind, GoalKind::Reposition);
}

TEST(ViewPoint, ViewPointGetsTheVehicleClearanceAndTheClusterIsDirect) {
  std::vector<octomap::OcTreeKey> occ;
  const Flight before = fly(0.0);
  const Flight run = fly(1.0, &occ);
  ASSERT_EQ(run.hole.size(), 2u);
  ASSERT_EQ(before.hole.size(), 2u);
  mapping::Mapper m;
  buildMap(m);
  for (std::size_t i = 0; i < run.hole.size(); ++i) {
    const Eigen::Vector3d v = run.hole[i].cluster.view_point_W;
    // No occupied cell centre within clearance + half a cell (the D*+ layer's rule).
    EXPECT_GE(clearanceOf(v, occ), 1.1 - 1e-9) << v.transpose();
    // A known free cell, moved at most max_shift (1 m, one cell a step) from the old one.
    const octomap::OcTreeNode* n = m.tree().search(v.x(), v.y(), v.z());
    ASSERT_NE(n, nullptr);
    EXPECT_FALSE(m.tree().isNodeOccupied(n));
    EXPECT_LE((v - before.hole[i].cluster.view_point_W).cwiseAbs().maxCoeff(), 1.0 + 1e-9);
    // The cluster keeps its cells and centroid: only where the vehicle goes changed.
    EXPECT_EQ(run.hole[i].cluster.num_cells, before.hole[i].cluster.num_cells);
    EXPECT_EQ(run.hole[i].cluster.centroid_W, before.hole[i].cluster.centroid_W);
    // Straight ahead and now reachable in a straight line: directly accessible.
    EXPECT_TRUE(run.hole[i].direct) << v.transpose();
  }
  ASSERT_EQ(run.r.kind, GoalKind::Direct);
  EXPECT_GT(run.r.goal_W.x(), 3.9);
  EXPECT_LT(run.r.goal_W.x(), 6.1);
}

TEST(ViewPoint, OpenSpaceViewPointIsUnchanged) {
  // Far from every wall the centroid cell already has the clearance.
  mapping::Mapper m;
  std::vector<octomap::OcTreeKey> free;
  addBox(free, CellBox{0, 49, -15, 15, -15, 15});  // 10 x 6 x 6 m of free space, no wall
  m.insertCells(free, {});
  Explorer off(config(0.0)), on(config(1.0));
  const Eigen::Vector3d p(1.1, 0.1, 0.1);
  const auto a = off.update(m, p, Eigen::Vector3d::UnitX(), 0.0);
  const auto b = on.update(m, p, Eigen::Vector3d::UnitX(), 0.0);
  ASSERT_EQ(a.num_clusters, b.num_clusters);
  const auto ca = off.store().clusters(), cb = on.store().clusters();
  for (std::size_t i = 0; i < ca.size(); ++i) EXPECT_EQ(ca[i].view_point_W, cb[i].view_point_W);
}

// ViewPointClearance::find by its definition, cell by cell with OcTree::search
// (no block cache, no block skipping, no fast path): from start, while an
// occupied cell centre lies within the clearance radius (in half cells: offset o
// with 4|o|^2 < r2), step one 26-neighbour cell along the push
// -sum (r2 - 4|o|^2) o (axes with at least half the largest share move); done at
// the first cell with none (if it is free), given up after max_steps moves.
bool findByDefinition(const octomap::OcTree& t, double clearance_m, double max_shift_m,
                      const octomap::OcTreeKey& start, octomap::OcTreeKey& out) {
  const double res = t.getResolution();
  const double r_half = 2.0 * clearance_m / res + 1.0;
  const int r2 = static_cast<int>(std::ceil(r_half * r_half - 1e-9));
  const int reach = static_cast<int>(std::ceil(r_half / 2.0));
  const int max_steps = static_cast<int>(std::floor(max_shift_m / res + 1e-9));
  const auto inRange = [](int x, int y, int z) {
    return x >= 0 && y >= 0 && z >= 0 && x <= 0xFFFF && y <= 0xFFFF && z <= 0xFFFF;
  };
  const auto keyOf = [](int x, int y, int z) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                              static_cast<octomap::key_type>(z));
  };
  int k[3] = {start[0], start[1], start[2]};
  for (int step = 0; step <= max_steps; ++step) {
    if (!inRange(k[0], k[1], k[2])) return false;
    const octomap::OcTreeNode* self = t.search(keyOf(k[0], k[1], k[2]));
    const bool free = self != nullptr && !t.isNodeOccupied(self);
    std::int64_t push[3] = {0, 0, 0};
    bool any = false;
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          const int d2 = 4 * (dx * dx + dy * dy + dz * dz);
          if (d2 >= r2 || !inRange(k[0] + dx, k[1] + dy, k[2] + dz)) continue;
          const octomap::OcTreeNode* n = t.search(keyOf(k[0] + dx, k[1] + dy, k[2] + dz));
          if (n == nullptr || !t.isNodeOccupied(n)) continue;
          any = true;
          push[0] -= static_cast<std::int64_t>(r2 - d2) * dx;
          push[1] -= static_cast<std::int64_t>(r2 - d2) * dy;
          push[2] -= static_cast<std::int64_t>(r2 - d2) * dz;
        }
    if (!any) {
      if (!free) return false;
      out = keyOf(k[0], k[1], k[2]);
      return true;
    }
    const std::int64_t m = std::max({std::llabs(push[0]), std::llabs(push[1]), std::llabs(push[2])});
    if (m == 0) return false;
    for (int a = 0; a < 3; ++a)
      if (2 * std::llabs(push[a]) >= m) k[a] += push[a] > 0 ? 1 : -1;
  }
  return false;
}

struct Agreement {
  int queries = 0, moved = 0, kept = 0, none = 0, mismatches = 0;
};

// find() (the reader's blocks, read block by block) against the definition on
// every given start cell, with several clearances and shifts.
Agreement compareWithDefinition(const mapping::Mapper& m, const std::vector<octomap::OcTreeKey>& starts,
                                CellStateReader& reader) {
  Agreement a;
  // 1.2 / 1.0: the flight's (flight/config/tuning.yaml); 1.0 / 6.0 reaches
  // beyond 64 cells, where find() sums cell by cell instead of by columns.
  const double clearances[] = {1.0, 0.5, 0.3, 1.3, 1.2, 1.0};
  const double shifts[] = {1.0, 0.6, 1.0, 2.0, 1.0, 6.0};
  for (int c = 0; c < 6; ++c) {
    const ViewPointClearance vp(clearances[c], shifts[c], m.tree().getResolution());
    for (const auto& s : starts) {
      octomap::OcTreeKey got(0, 0, 0), want(0, 0, 0);
      const bool found = vp.find(reader, s, got);
      const bool expected = findByDefinition(m.tree(), clearances[c], shifts[c], s, want);
      ++a.queries;
      if (found != expected || (found && !(got == want))) {
        if (++a.mismatches <= 5)
          ADD_FAILURE() << "clearance " << clearances[c] << " shift " << shifts[c] << " start " << s[0] << " "
                        << s[1] << " " << s[2] << ": found " << found << " vs " << expected;
        continue;
      }
      if (!found) {
        ++a.none;
      } else if (got == s) {
        ++a.kept;
      } else {
        ++a.moved;
      }
    }
  }
  return a;
}

TEST(ViewPoint, FindEqualsTheDefinitionOnRandomMaps) {
  // Free space with random occupied balls and unknown pockets, 9.6 m a side and
  // not aligned to the 8^3 blocks, so spheres cross block borders in every way;
  // the starts are random cells of it (free, unknown and occupied).
  for (unsigned seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> cell(-21, 26);
    std::uniform_real_distribution<double> radius(0.5, 4.0);
    const CellBox box{-21, 26, -21, 26, -21, 26};
    struct Ball {
      int x, y, z;
      double r;
      bool occupied;
    };
    std::vector<Ball> balls;
    for (int i = 0; i < 40; ++i) balls.push_back({cell(rng), cell(rng), cell(rng), radius(rng), i % 4 != 0});
    std::vector<octomap::OcTreeKey> free, occ, starts;
    for (int x = box.x0; x <= box.x1; ++x)
      for (int y = box.y0; y <= box.y1; ++y)
        for (int z = box.z0; z <= box.z1; ++z) {
          int kind = 1;  // 0 unknown, 1 free, 2 occupied: the last ball containing the cell wins
          for (const Ball& b : balls)
            if (std::hypot(x - b.x, y - b.y, z - b.z) < b.r) kind = b.occupied ? 2 : 0;
          if (kind == 1) free.push_back(cellKey(x, y, z));
          if (kind == 2) occ.push_back(cellKey(x, y, z));
        }
    mapping::Mapper m;
    m.insertCells(free, occ);
    for (int i = 0; i < 700; ++i) starts.push_back(cellKey(cell(rng), cell(rng), cell(rng)));
    CellStateReader reader(m.tree());
    const Agreement a = compareWithDefinition(m, starts, reader);
    EXPECT_EQ(a.mismatches, 0) << "seed " << seed;
    // The starts cover every outcome: moved, kept (clear already) and not found.
    EXPECT_GT(a.moved, 250) << "seed " << seed;
    EXPECT_GT(a.kept, 50) << "seed " << seed;
    EXPECT_GT(a.none, 50) << "seed " << seed;
    // The map changes (occupied cells freed, free and unknown ones occupied) and
    // the reader's cached blocks, occupied bits included, are patched from the
    // change log as the explorer does: still the definition's answers.
    m.resetChangeDetection();
    std::vector<octomap::OcTreeKey> freed, occupied;
    for (int i = 0; i < 3000; ++i) {
      const octomap::OcTreeKey k = cellKey(cell(rng), cell(rng), cell(rng));
      (i % 2 ? freed : occupied).push_back(k);
    }
    m.insertCells(freed, occupied);
    ASSERT_FALSE(m.changedCells().empty());
    reader.patch(m.changedCells().begin(), m.changedCells().end(),
                 [](const mapping::ChangedCell& c) -> const octomap::OcTreeKey& { return c.key; },
                 [](const mapping::ChangedCell& c) { return c.occupied; });
    const Agreement b = compareWithDefinition(m, starts, reader);
    EXPECT_EQ(b.mismatches, 0) << "seed " << seed << " after the change";
    EXPECT_NE(b.moved, a.moved) << "seed " << seed << ": the change moved no view point";
  }
}

TEST(ViewPoint, FindEqualsTheDefinitionAtTheKeyRangeLimit) {
  // A wall along the key range's lower corner: the sphere reaches off the range,
  // where no cell is read (the definition skips those offsets).
  std::vector<octomap::OcTreeKey> free, occ, starts;
  const auto key = [](int x, int y, int z) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                              static_cast<octomap::key_type>(z));
  };
  for (int x = 0; x < 20; ++x)
    for (int y = 0; y < 20; ++y)
      for (int z = 0; z < 20; ++z) {
        if (x == 3 || (y == 9 && z < 6)) {
          occ.push_back(key(x, y, z));
        } else if (x + y + z != 25) {  // a diagonal sheet stays unknown
          free.push_back(key(x, y, z));
        }
        if (x < 12 && y < 12 && z < 12) starts.push_back(key(x, y, z));
      }
  mapping::Mapper m;
  m.insertCells(free, occ);
  CellStateReader reader(m.tree());
  const Agreement a = compareWithDefinition(m, starts, reader);
  EXPECT_EQ(a.mismatches, 0);
  EXPECT_GT(a.moved, 100);
}

TEST(ViewPoint, BadClearanceConfigNamesTheField) {
  Explorer::Config c;
  c.view_point_clearance_m = -1.0;
  try {
    Explorer e(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("view_point_clearance_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mcq::explorer
