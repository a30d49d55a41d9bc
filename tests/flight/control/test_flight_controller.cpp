// FlightController without the simulator: scheduling, hover output, input/config errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control/flight_controller.hpp"

using namespace mcq::control;

namespace {
FlightController::Input hoverInput(double t) {
  FlightController::Input in;
  in.t_s = t;
  in.p_W = Eigen::Vector3d(1, 2, 3);
  in.p_ref_W = in.p_W;
  return in;
}
}  // namespace

TEST(ControlFlightController, NmpcAtTwentyHertzAttitudeEveryCall) {
  FlightController fc;
  for (int i = 0; i < 200; ++i) fc.update(hoverInput(i * 0.005));  // 1 s at 200 Hz
  EXPECT_EQ(fc.nmpcStatistics().solves, 20);
}

TEST(ControlFlightController, HoverAtReferenceGivesHoverSpeeds) {
  const VehicleConfig v;
  FlightController fc(makeFlightControllerConfig(v));
  std::array<double, 8> om{};
  for (int i = 0; i < 40; ++i) om = fc.update(hoverInput(i * 0.005));
  const double omega_h = std::sqrt(v.mass_kg * v.gravity_m_s2 / (8 * v.thrust_coeff_N_s2));
  for (double o : om) EXPECT_NEAR(o, omega_h, 0.5);
  EXPECT_NEAR(fc.attitudeSetpoint().thrust_m_s2, v.gravity_m_s2, 1e-3);
  EXPECT_NEAR(fc.attitudeSetpoint().roll_rad, 0.0, 1e-4);
}

TEST(ControlFlightController, RejectsBadInputNamingTheField) {
  FlightController fc;
  fc.update(hoverInput(0.0));
  FlightController::Input in = hoverInput(0.005);
  in.v_W.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    fc.update(in);
    FAIL() << "no throw";
  } catch (const ControlInputError& e) {
    EXPECT_NE(std::string(e.what()).find("v_W"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fc.update(hoverInput(-1.0)), ControlInputError);  // time went backwards
  EXPECT_THROW(fc.setMaxSpeed(0.0), ControlConfigError);
}

TEST(ControlFlightController, RejectsBadConfigNamingTheField) {
  NmpcConfig c;
  c.model.tau_roll_s = 0.0;
  try {
    Nmpc n(c);
    FAIL() << "no throw";
  } catch (const ControlConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tau_roll_s"), std::string::npos) << e.what();
  }
  NmpcConfig b;
  b.bounds.thrust_min_m_s2 = 8.0;
  EXPECT_THROW(Nmpc{b}, ControlConfigError);
}
