#include <cmath>

#include <gtest/gtest.h>

#include "mission/energy.hpp"

namespace mcq::mission {
namespace {

TEST(Energy, KnownAnswer) {
  EnergyModelConfig c;
  c.return_speed_m_s = 0.8;
  c.margin_frac = 0.25;
  c.landing_time_s = 10.0;
  // 400 W, 100 m at 0.8 m/s = 125 s -> 50 kJ, *1.25 = 62.5 kJ, + 4 kJ landing.
  EXPECT_NEAR(energyToHome_J(100.0, 400.0, c), 66500.0, 1e-6);
  EXPECT_NEAR(energyPerMetre_J_m(400.0, c), 625.0, 1e-9);
  EXPECT_NEAR(energyToHome_J(0.0, 400.0, c), 4000.0, 1e-9);
}

TEST(Energy, BadInputMeansCannotMakeIt) {
  EXPECT_TRUE(std::isinf(energyToHome_J(-1.0, 400.0)));
  EXPECT_TRUE(std::isinf(energyToHome_J(NAN, 400.0)));
  EXPECT_TRUE(std::isinf(energyToHome_J(10.0, -5.0)));
  EnergyModelConfig c;
  c.return_speed_m_s = 0.0;
  EXPECT_TRUE(std::isinf(energyToHome_J(10.0, 400.0, c)));
}

}  // namespace
}  // namespace mcq::mission
