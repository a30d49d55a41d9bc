// Allocation matrix (paper Eq. 1) and rotor geometry.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "dynamics/allocation.hpp"

namespace mcq::dynamics {
namespace {

TEST(DynamicsAllocation, MatchesPaperEq1Entries) {
  const VehicleParams p = VehicleParams::marsBaseline();
  const auto A = allocationMatrix(p);
  const double kt = p.K_T_N_s2, d = p.arm_m, kd = p.K_D_Nm_s2;
  const double row2[8] = {0, 0, d * kt, d * kt, 0, 0, -d * kt, -d * kt};
  const double row3[8] = {d * kt, d * kt, 0, 0, -d * kt, -d * kt, 0, 0};
  const double row4[8] = {-kd, kd, -kd, kd, -kd, kd, -kd, kd};
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(A(0, i), kt) << "rotor " << i + 1;
    EXPECT_DOUBLE_EQ(A(1, i), row2[i]) << "rotor " << i + 1;
    EXPECT_DOUBLE_EQ(A(2, i), row3[i]) << "rotor " << i + 1;
    EXPECT_DOUBLE_EQ(A(3, i), row4[i]) << "rotor " << i + 1;
  }
}

// Rows 2-3 of Eq. 1 must equal the moment r_i x (0,0,T_i) of the rotor
// positions of the shared baseline, and row 4 the drag reaction of the spin
// directions: the allocation and the geometry used by the simulator agree.
TEST(DynamicsAllocation, RowsAgreeWithGeometryAndSpin) {
  const VehicleParams p = VehicleParams::marsBaseline();
  const auto A = allocationMatrix(p);
  for (int i = 0; i < kNumRotors; ++i) {
    const Eigen::Vector3d r = rotorPosition_B(p, i);
    const Eigen::Vector3d m = r.cross(Eigen::Vector3d(0, 0, p.K_T_N_s2));
    EXPECT_NEAR(A(1, i), m.x(), 1e-15) << "rotor " << i + 1;
    EXPECT_NEAR(A(2, i), m.y(), 1e-15) << "rotor " << i + 1;
    EXPECT_NEAR(A(3, i), -spinDirection(i) * p.K_D_Nm_s2, 1e-18) << "rotor " << i + 1;
  }
  EXPECT_DOUBLE_EQ(rotorPosition_B(p, 0).x(), -p.arm_m);  // pair (1,2) behind
  EXPECT_DOUBLE_EQ(rotorPosition_B(p, 2).y(), p.arm_m);   // pair (3,4) left
  EXPECT_THROW(rotorPosition_B(p, 8), std::out_of_range);
}

TEST(DynamicsAllocation, WrenchOfEqualSpeedsIsPureThrust) {
  const VehicleParams p = VehicleParams::marsBaseline();
  std::array<double, 8> om{};
  om.fill(p.hoverOmega_rad_s());
  const Eigen::Vector4d w = rotorWrench(p, om);
  EXPECT_NEAR(w[0], p.weight_N(), 1e-12);
  EXPECT_NEAR(w.tail<3>().norm(), 0.0, 1e-15);
  // Rotor 1 alone faster: pitch-up torque (+y) from the rear pair, yaw negative.
  om[0] += 10.0;
  const Eigen::Vector4d w1 = rotorWrench(p, om);
  EXPECT_GT(w1[2], 0.0);
  EXPECT_LT(w1[3], 0.0);
  EXPECT_NEAR(w1[1], 0.0, 1e-15);
}

}  // namespace
}  // namespace mcq::dynamics
