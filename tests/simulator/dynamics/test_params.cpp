// VehicleParams: baseline numbers, analytic hover values, YAML errors.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "dynamics/vehicle_params.hpp"

namespace mcq::dynamics {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(MCQ_BINARY_DIR) + "/test_dynamics_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// Expects fromYaml(text) to throw a ParamsError whose field is `field`.
void expectFieldError(const std::string& name, const std::string& text, const std::string& field) {
  const std::string path = writeTemp(name, text);
  try {
    VehicleParams::fromYaml(path);
    ADD_FAILURE() << "no error for " << name;
  } catch (const ParamsError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(DynamicsParams, BaselineIsValidAndMatchesSharedNumbers) {
  const VehicleParams p = VehicleParams::marsBaseline();
  EXPECT_NO_THROW(p.validate());
  // K_T = C_T rho A R^2 with C_T = 0.012 (docs/vehicle.md).
  const double A = M_PI * 0.4 * 0.4;
  EXPECT_NEAR(p.K_T_N_s2, 0.012 * 0.017 * A * 0.16, 1e-9);
  EXPECT_NEAR(p.rotorDiskArea_m2(), A, 1e-12);
}

TEST(DynamicsParams, HoverOmegaIsAnalytic) {
  VehicleParams p = VehicleParams::marsBaseline();
  // m g = 8 K_T Omega^2
  EXPECT_NEAR(p.hoverOmega_rad_s(), std::sqrt(2.5 * 3.721 / (8.0 * 1.6407e-5)), 1e-9);
  EXPECT_NEAR(p.hoverOmega_rad_s(), 266.2, 0.1);
  p.mass_kg *= 4.0;  // thrust ~ Omega^2: four times the mass doubles the speed
  EXPECT_NEAR(p.hoverOmega_rad_s(), 2.0 * VehicleParams::marsBaseline().hoverOmega_rad_s(), 1e-9);
}

TEST(DynamicsParams, IdealHoverPowerFromMomentumTheory) {
  const VehicleParams p = VehicleParams::marsBaseline();
  const double T = 2.5 * 3.721 / 8.0;
  const double A = M_PI * 0.16;
  EXPECT_NEAR(p.idealHoverPowerPerRotor_W(), T * std::sqrt(T / (2.0 * 0.017 * A)), 1e-9);
  EXPECT_NEAR(p.atmosphere.speedOfSound_m_s(), std::sqrt(1.289 * 188.9 * 223.0), 1e-9);
}

TEST(DynamicsParams, ShippedYamlLoadsAsBaseline) {
  const VehicleParams p = VehicleParams::fromYaml(std::string(MCQ_DYNAMICS_PARAMS_DIR) +
                                                  "/mcq_baseline.yaml");
  const VehicleParams b = VehicleParams::marsBaseline();
  EXPECT_DOUBLE_EQ(p.mass_kg, b.mass_kg);
  EXPECT_DOUBLE_EQ(p.K_T_N_s2, b.K_T_N_s2);
  EXPECT_DOUBLE_EQ(p.K_D_Nm_s2, b.K_D_Nm_s2);
  EXPECT_TRUE(p.inertia_kg_m2.isApprox(b.inertia_kg_m2));
  EXPECT_DOUBLE_EQ(p.motor.resistance_ohm, b.motor.resistance_ohm);
  EXPECT_DOUBLE_EQ(p.battery.capacity_Wh, b.battery.capacity_Wh);
  EXPECT_DOUBLE_EQ(p.p_B_lidar_m.z(), 0.15);
}

TEST(DynamicsParams, YamlOverridesApply) {
  const std::string path = writeTemp("override",
                                     "mass_kg: 3.0\n"
                                     "inertia_kg_m2: [0.2, 0.01, 0, 0.01, 0.2, 0, 0, 0, 0.3]\n"
                                     "linear_drag_N_s_m: 0.1\n"
                                     "battery: {capacity_Wh: 40}\n");
  const VehicleParams p = VehicleParams::fromYaml(path);
  EXPECT_DOUBLE_EQ(p.mass_kg, 3.0);
  EXPECT_DOUBLE_EQ(p.inertia_kg_m2(0, 1), 0.01);
  EXPECT_DOUBLE_EQ(p.inertia_kg_m2(2, 2), 0.3);
  EXPECT_DOUBLE_EQ(p.linear_drag_N_s_m.y(), 0.1);
  EXPECT_DOUBLE_EQ(p.battery.capacity_Wh, 40.0);
  EXPECT_DOUBLE_EQ(p.arm_m, 0.6);  // untouched keys keep the baseline
  std::remove(path.c_str());
}

TEST(DynamicsParams, YamlErrorsNameTheField) {
  expectFieldError("mistyped", "mass_kg: heavy\n", "mass_kg");
  expectFieldError("negative", "mass_kg: -1.0\n", "mass_kg");
  expectFieldError("typo_key", "mass_kgg: 2.5\n", "mass_kgg");
  expectFieldError("nested_type", "motor:\n  resistance_ohm: [1, 2]\n", "motor.resistance_ohm");
  expectFieldError("nested_range", "atmosphere:\n  rho_kg_m3: 0\n", "atmosphere.rho_kg_m3");
  expectFieldError("nested_unknown", "battery:\n  capacity_wh: 40\n", "battery.capacity_wh");
  expectFieldError("vector_len", "p_B_lidar_m: [0, 0]\n", "p_B_lidar_m");
  expectFieldError("vector_elem", "p_B_lidar_m: [0, x, 0]\n", "p_B_lidar_m[1]");
  expectFieldError("inertia_neg", "inertia_kg_m2: [0.1, -0.1, 0.2]\n", "inertia_kg_m2");
  // Table 1's K_T = 0.6 cannot be a coefficient for Omega in rad/s.
  expectFieldError("table1_kt", "K_T_N_s2: 0.6\n", "K_T_N_s2");
  // Too heavy to hover below the speed limit.
  expectFieldError("no_hover", "mass_kg: 10.0\n", "omega_max_rad_s");
  expectFieldError("omega_order", "omega_min_rad_s: 500\n", "omega_max_rad_s");
  expectFieldError("esc_eff", "motor: {esc_efficiency: 1.5}\n", "motor.esc_efficiency");
}

TEST(DynamicsParams, MissingOrBrokenFileIsReported) {
  try {
    VehicleParams::fromYaml("/nonexistent/mcq.yaml");
    ADD_FAILURE();
  } catch (const ParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mcq.yaml"), std::string::npos);
  }
  const std::string path = writeTemp("broken", "mass_kg: [1, 2\n");
  EXPECT_THROW(VehicleParams::fromYaml(path), ParamsError);
  std::remove(path.c_str());
}

// Every error of a file names the file and the line of the bad key or value,
// also a value that only validate() refuses (checked after the whole file).
TEST(DynamicsParams, FileErrorsNameFileAndLine) {
  struct Case {
    const char* name;
    const char* text;
    const char* field;
    int line;
  };
  const Case cases[] = {
      {"line_type", "mass_kg: 2.5\narm_m: 0.6\nmotor_tau_s: fast\n", "motor_tau_s", 3},
      {"line_unknown", "mass_kg: 2.5\nbattery:\n  capacity_Wh: 90\n  capacty: 1\n", "battery.capacty", 4},
      {"line_validate", "mass_kg: 2.5\natmosphere:\n  g_m_s2: 3.721\n  rho_kg_m3: -0.01\n",
       "atmosphere.rho_kg_m3", 4},
      {"line_twice", "mass_kg: 2.5\nmass_kg: 2.6\n", "mass_kg", 2},
      {"line_density_ref", "coefficients_rho_kg_m3: 0\n", "coefficients_rho_kg_m3", 1},
  };
  for (const auto& c : cases) {
    const std::string path = writeTemp(c.name, c.text);
    try {
      VehicleParams::fromYaml(path);
      ADD_FAILURE() << "no error for " << c.name;
    } catch (const ParamsError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.file(), path);
      const std::string prefix = path + ":" + std::to_string(c.line) + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    }
    std::remove(path.c_str());
  }
}

TEST(DynamicsParams, ShippedBigBatteryVehicleIsTheBaselineWithTwiceTheEnergy) {
  const VehicleParams p = VehicleParams::fromYaml(std::string(MCQ_DYNAMICS_PARAMS_DIR) + "/mcq-120wh.yaml");
  const VehicleParams b = VehicleParams::marsBaseline();
  EXPECT_DOUBLE_EQ(p.battery.capacity_Wh, 2.0 * b.battery.capacity_Wh);
  EXPECT_DOUBLE_EQ(p.mass_kg, b.mass_kg);
  EXPECT_DOUBLE_EQ(p.hoverOmega_rad_s(), b.hoverOmega_rad_s());
}

TEST(DynamicsParams, BiggerBatteryAndThinnerAirLoad) {
  const std::string path = writeTemp("bigger", "battery:\n  capacity_Wh: 120\natmosphere:\n  rho_kg_m3: 0.0085\n");
  const VehicleParams p = VehicleParams::fromYaml(path);
  EXPECT_DOUBLE_EQ(p.battery.capacity_Wh, 120.0);
  EXPECT_DOUBLE_EQ(p.densityRatio(), 0.5);
  EXPECT_DOUBLE_EQ(p.thrustCoefficient_N_s2(), 0.5 * p.K_T_N_s2);
  // Half the density: the hover speed grows by sqrt(2) (m g = 8 K_T rho/rho0 Omega^2).
  EXPECT_NEAR(p.hoverOmega_rad_s(), std::sqrt(2.0) * VehicleParams::marsBaseline().hoverOmega_rad_s(), 1e-9);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mcq::dynamics
