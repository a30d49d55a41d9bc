// The direction of travel of Alg. 2 (directionOfTravel: paper Eq. 2 from the
// estimated velocity, in the horizontal plane), and why: on a hand-built
// corridor whose ceiling opens into a short shaft just behind the vehicle, the
// end of a vertical take-off climb must pick the frontier ahead (heading), not
// the one up the shaft behind. With V_fwd = the normalised 3D displacement
// since the last scan, it would pick the shaft: in the long tube that sends the
// vehicle back to the skylight, up its shaft and out of the open top
// (test_integration_energy_return).
#include <gtest/gtest.h>

#include <cmath>

#include "autonomy/direction_of_travel.hpp"
#include "explorer/explorer.hpp"
#include "map_builder.hpp"  // tests/flight/explorer

namespace mcq::autonomy {
namespace {

using explorer::testing::addBox;
using explorer::testing::addWalls;
using explorer::testing::CellBox;

constexpr double kFloor = 0.2;  // flight stack: explore_speed_floor_m_s

TEST(DirectionOfTravel, IsTheHorizontalDisplacementOrTheHeading) {
  // Moving sideways: the horizontal part, normalised; its climb is ignored.
  const Eigen::Vector3d a = directionOfTravel({0.6, 0.8, 0.5}, 0.0, kFloor);
  EXPECT_NEAR(a.x(), 0.6, 1e-12);
  EXPECT_NEAR(a.y(), 0.8, 1e-12);
  EXPECT_EQ(a.z(), 0.0);
  // A vertical climb (take-off at 0.5 m/s, a few cm/s of drift): the heading.
  const Eigen::Vector3d b = directionOfTravel({0.04, -0.03, 0.5}, M_PI / 2, kFloor);
  EXPECT_NEAR(b.x(), 0.0, 1e-12);
  EXPECT_NEAR(b.y(), 1.0, 1e-12);
  EXPECT_EQ(b.z(), 0.0);
  // Hover: the heading.
  const Eigen::Vector3d c = directionOfTravel(Eigen::Vector3d::Zero(), M_PI, kFloor);
  EXPECT_NEAR(c.x(), -1.0, 1e-12);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
  // Just above the floor: the displacement.
  const Eigen::Vector3d d = directionOfTravel({0.0, -0.21, 0.0}, 0.0, kFloor);
  EXPECT_NEAR(d.y(), -1.0, 1e-12);
}

// Corridor x in [-2, 10) m, y in [-1.6, 1.6), z in [0, 2.8), walled, open at the
// +x end; its ceiling opens at x in [-2, 0), y in [-1.2, 1.2) into a shaft up to
// z = 3.4 m, open on top. The vehicle hovers under the shaft's +x edge. Frontiers:
// the +x end (10.4 m ahead) and the shaft top (z = 3.3 m, 1.3 m above the
// vehicle and about 0.5 m behind it).
const CellBox kCorridor{-10, 49, -8, 7, 0, 13};
const CellBox kShaft{-10, -1, -6, 5, 14, 16};
const Eigen::Vector3d kVehicle(-0.5, 0.1, 2.0);

void buildMap(mapping::Mapper& m) {
  std::vector<octomap::OcTreeKey> free, walls, occ;
  addBox(free, kCorridor);
  addBox(free, kShaft);
  const bool corridor_open[6] = {false, true, false, false, false, false};
  const bool shaft_open[6] = {false, false, false, false, true, true};
  addWalls(walls, kCorridor, corridor_open);
  addWalls(walls, kShaft, shaft_open);
  for (const auto& k : walls) {
    const int x = k[0] - 32768, y = k[1] - 32768, z = k[2] - 32768;
    const bool in_shaft = x >= kShaft.x0 && x <= kShaft.x1 && y >= kShaft.y0 && y <= kShaft.y1 &&
                          z >= kShaft.z0 && z <= kShaft.z1;
    if (!in_shaft) occ.push_back(k);  // the shaft opens the ceiling
  }
  m.insertCells(free, occ);
}

explorer::Explorer::Config config() {
  explorer::Explorer::Config c;  // n = 3, theta = 90 deg, h_r = 1.5 m
  c.detector.known_radius_m = 1.0;  // the shaft top stays outside the known sphere
  return c;
}

TEST(DirectionOfTravel, TakeOffClimbPicksTheFrontierAheadNotTheShaftAbove) {
  // The last scan of the take-off climb: 0.5 m/s up, a few cm/s of drift, heading +x.
  const Eigen::Vector3d climb(-0.04, 0.03, 0.5);
  {
    // Old rule: the 3D displacement is "up", the shaft top is within theta/2 of
    // it and within h_r: it is D and the least alpha.
    mapping::Mapper m;
    buildMap(m);
    explorer::Explorer e(config());
    const auto r = e.update(m, kVehicle, climb.normalized(), 0.0);
    ASSERT_EQ(r.kind, explorer::GoalKind::Direct);
    EXPECT_GT(r.goal_W.z(), 2.8) << r.goal_W.transpose();
    EXPECT_LT(r.goal_W.x(), 0.0) << r.goal_W.transpose();
  }
  mapping::Mapper m;
  buildMap(m);
  explorer::Explorer e(config());
  const auto r = e.update(m, kVehicle, directionOfTravel(climb, 0.0, kFloor), 0.0);
  ASSERT_EQ(r.kind, explorer::GoalKind::Direct);
  EXPECT_NEAR(r.goal_W.x(), 9.9, 1e-6) << r.goal_W.transpose();
  EXPECT_LT(r.alpha_rad, 0.2);
  // The shaft is behind now: in I, not D.
  int shaft_direct = 0, shaft_clusters = 0;
  for (const auto& c : e.classified())
    if (c.cluster.view_point_W.z() > 2.8) {
      ++shaft_clusters;
      shaft_direct += c.direct ? 1 : 0;
    }
  EXPECT_GT(shaft_clusters, 0);
  EXPECT_EQ(shaft_direct, 0);
}

}  // namespace
}  // namespace mcq::autonomy
