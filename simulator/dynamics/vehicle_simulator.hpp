// 6-DOF rigid-body dynamics of the MCQ with eight first-order rotors and the
// battery energy, integrated together by SUNDIALS CVODE (docs/dynamics.md).
//
// Usage (lockstep, time passed in):
//   VehicleSimulator sim(cfg);
//   sim.reset(initial_state);
//   loop: sim.setRotorCommand(cmd); sim.step(0.005); read sim.state(), sim.energy().
//
// CVODE headers are kept out of this header (pimpl).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "dynamics/rigid_body_state.hpp"
#include "dynamics/vehicle_params.hpp"

namespace mcq::dynamics {

// Integrator failure or bad arguments to step()/reset().
class DynamicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BatteryConfig {
  double initial_soc = 1.0;  // state of charge at reset(), 0..1
};

class VehicleSimulator {
 public:
  enum class Method {
    // Adams-Moulton + fixed-point iteration: the MCQ model is not stiff at the
    // baseline (fastest mode: rotors, 1/tau_m = 20 1/s), no Jacobian needed.
    kAdamsFixedPoint,
    // BDF + Newton with the SUNDIALS dense linear solver: for stiff variants
    // (e.g. motor_tau_s of a few ms); ~2.5x slower at the baseline.
    kBdfNewtonDense,
  };

  struct Config {
    VehicleParams vehicle = VehicleParams::marsBaseline();
    double rel_tol = 1e-6;
    double abs_tol = 1e-8;
    double max_internal_step_s = 0.01;  // cap on CVODE's internal step (0 = no cap)
    Method method = Method::kAdamsFixedPoint;
    // A new rotor command makes the rotor derivatives jump at the step
    // boundary (the stop time keeps every internal step on one side of it).
    // If any rotor command changes by more than this (rad/s), CVODE is
    // restarted there (CVodeReInit: clean history, order 1), which applies the
    // command exactly as a zero-order hold. Changes up to the threshold keep
    // the history: slightly fewer internal steps, but the multistep formula then
    // blends old and new right-hand sides, i.e. the change acts up to about
    // half a step early, an error the tolerances do not control (measured in
    // docs/dynamics.md). 0 (default) = exact; +inf = never restart.
    double restart_threshold_rad_s = 0.0;
    // First internal step after a restart: > 0 this value (s), 0 CVODE's own
    // (conservative) estimate, < 0 the step CVODE would have tried next before
    // the restart (default: ~2.4x fewer internal steps with a 200 Hz
    // controller; the error test still rejects a step that is too long).
    double restart_initial_step_s = -1.0;
    BatteryConfig battery;
  };

  VehicleSimulator();  // baseline vehicle, default tolerances
  explicit VehicleSimulator(const Config& config);
  ~VehicleSimulator();
  VehicleSimulator(const VehicleSimulator&) = delete;
  VehicleSimulator& operator=(const VehicleSimulator&) = delete;
  VehicleSimulator(VehicleSimulator&&) noexcept;
  VehicleSimulator& operator=(VehicleSimulator&&) noexcept;

  // Sets the state at time t_s, zeroes the energy used, restores the battery to
  // initial_soc. Rotor speeds of the state are clamped to the limits and also
  // become the rotor command. Throws DynamicsError on non-finite values.
  void reset(const RigidBodyState& state, double t_s = 0.0);

  // Rotor speed set-points (rad/s), held until the next call. Values are
  // clamped to [omega_min, omega_max]; if any value is NaN/inf the whole
  // command is rejected, the previous one is kept and false is returned.
  bool setRotorCommand(const std::array<double, 8>& omega_cmd_rad_s);
  const std::array<double, 8>& rotorCommand() const;

  // Advances by dt_s (> 0) with the current command. Throws DynamicsError on
  // bad dt or integrator failure.
  void step(double dt_s);

  const RigidBodyState& state() const;
  const EnergyState& energy() const;
  double time_s() const;

  // Specific force (what an accelerometer at the CoM reads) in B, m/s^2:
  // (thrust + drag + support force) / m. Hovering reads (0, 0, g).
  Eigen::Vector3d specificForce_B() const;
  // Acceleration of the CoM in W (m/s^2), at the current state and command.
  Eigen::Vector3d acceleration_W() const;

  // Ground support (e.g. the lava-tube floor under the vehicle): when the
  // vehicle reaches z_W from above it touches down (velocity and body rates
  // zeroed, roll/pitch levelled, yaw kept); while upward thrust <= weight it
  // rests there (no penetration, no sliding). Thrust > weight lifts it off.
  // -infinity (the default) disables the support.
  void setSupportHeight(double z_W);
  // Air density used from the next step on (thrust, rotor drag torque and
  // body drag scale with it, VehicleParams::densityRatio). Starts at the
  // vehicle's atmosphere.rho_kg_m3. Throws DynamicsError unless finite and > 0.
  void setAirDensity(double rho_kg_m3);
  double airDensity() const;
  double supportHeight() const;
  bool landed() const;

  const Config& config() const;

  // CVODE statistics since construction (for tests and benchmarks).
  struct Stats {
    long steps = 0;
    long rhs_evals = 0;
    long events = 0;  // touchdowns + lift-offs
  };
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcq::dynamics
