// Simulator state types shared with the simulator's DDS layer and the sensors.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mcq::dynamics {

struct RigidBodyState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();            // CoM position in W (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();            // CoM velocity in W (m/s)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity(); // body-to-world rotation
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();            // body rate in B (rad/s)
  std::array<double, 8> omega_rad_s{};                      // rotor speeds (>= 0)
};

struct EnergyState {
  std::array<double, 8> rotor_power_W{};  // electrical power drawn by each motor+ESC now
  double total_power_W = 0.0;             // sum of rotors + avionics, drawn from the battery
  double energy_used_J = 0.0;             // integral of total_power_W since reset
  double battery_capacity_J = 0.0;
  double soc = 1.0;                       // state of charge, 0..1 (clamped at 0 when depleted)
};

}  // namespace mcq::dynamics
