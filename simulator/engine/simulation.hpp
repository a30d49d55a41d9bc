#pragma once
// The simulated world around the vehicle, one physics step at a time: the
// rigid-body dynamics (CVODE), the lidar, the state estimate, the battery and
// collision detection. Pure C++: the simulator process (simulator/app) only
// moves its inputs and outputs over DDS and decides when to step (lockstep or
// real time). Time is the step counter; nothing here reads a clock.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/vehicle_simulator.hpp"
#include "faults/fault_schedule.hpp"
#include "sensors/imu.hpp"
#include "sensors/lidar.hpp"
#include "sensors/state_estimator.hpp"
#include "world/world.hpp"

namespace mcq::sim {

struct SimulationConfig {
  double dt_s = 0.005;             // physics step (200 Hz), one lockstep exchange
  double scan_period_s = 0.1;      // lidar at 10 Hz
  double battery_period_s = 0.1;   // battery telemetry at 10 Hz
  double collision_margin_m = 0.0; // added to the vehicle's bounding radius
  double landing_gear_height_m = 0.3;  // body origin above the floor when landed
  // Touching the floor right below at take-off/landing speeds is not a collision.
  double touchdown_max_vz_m_s = 1.0;   // descent speed onto the floor still counted as landing
  double touchdown_max_vxy_m_s = 0.5;
  // Ground contact within this angle of straight down is the landing gear's
  // (take-off, landing); outside it, the arms' and rotors': a collision.
  double touchdown_cone_deg = 45.0;
  dynamics::VehicleSimulator::Config vehicle;
  sensors::LidarConfig lidar;
  sensors::StateEstimator::Config estimator;
  sensors::ImuConfig imu;
  // Test-bench faults on simulated time (empty: a healthy vehicle).
  FaultSchedule faults;
  // Where the time goes (stageTimes()): a clock the process layer gives (the
  // library reads none); empty: nothing is timed. Never decided on.
  std::function<double()> stopwatch_s;
};

// Time spent in each stage of advance(), in the stopwatch's seconds.
struct SimulationStageTimes {
  double dynamics_s = 0.0;  // support height + the CVODE step
  double contact_s = 0.0;   // collision check against the world
  double outputs_s = 0.0;   // estimate, IMU, battery, faults (the scan not included)
  double lidar_s = 0.0;     // the lidar scans
  std::uint64_t steps = 0, scans = 0;
};

// The step's IMU sample: the AHRS's attitude and rate (the estimator's noisy
// ones) and the accelerometer's specific force, the mean over the step that
// ended now (what an IMU's integrated delta-velocity gives).
struct ImuOutput {
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d w_B{Eigen::Vector3d::Zero()};
  Eigen::Vector3d f_B{Eigen::Vector3d::Zero()};
};

// Something the simulator reports (collision, rejected command, ...).
struct SimEvent {
  double t_s = 0.0;
  std::string code;   // "collision", "collision_end", "command_rejected", ...
  std::string text;
  bool error = false;
};

class Simulation {
 public:
  Simulation(const SimulationConfig& config, std::shared_ptr<const world::World> world);

  // Outputs valid for the current step, before advance():
  std::uint64_t step() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * config_.dt_s; }
  std::int64_t time_ns() const;
  const sensors::Estimate& estimate() const { return estimate_; }
  // Every step, whatever the faults: the flight's attitude loop runs on it.
  const ImuOutput& imu() const { return imu_out_; }
  // True on the step at which a new scan was taken (scan() and scanSeq() updated).
  bool scanDue() const { return scan_due_; }
  // False while a state_dropout fault holds the navigation estimate back (not
  // published; the IMU sample still is, and the clock says so).
  bool estimateAvailable() const { return !config_.faults.stateDropped(time_s()); }
  const std::vector<sensors::LidarPoint>& scan() const { return scan_; }
  std::uint32_t scanSeq() const { return scan_seq_; }
  bool batteryDue() const { return battery_due_; }

  // Applies the rotor-speed command for this step. Non-finite or negative
  // values are rejected (the previous command stays) and reported as an event.
  // A degraded rotor (fault schedule) reaches only its fraction of the command.
  bool applyCommand(const std::array<double, 8>& omega_rad_s);

  // Integrates one step, checks contact with the world, and prepares the next
  // step's outputs (estimate, scan if due).
  void advance();

  // Events produced since the last call (collision begin/end, rejections).
  std::vector<SimEvent> takeEvents();

  const dynamics::RigidBodyState& truth() const { return vehicle_.state(); }
  // The battery as the power system measures it: the vehicle's energy model,
  // less any capacity a battery_cell_loss fault took away.
  const dynamics::EnergyState& energy() const { return energy_; }
  bool inContact() const { return in_contact_; }
  std::uint64_t collisions() const { return collisions_; }
  std::uint64_t rejectedCommands() const { return rejected_commands_; }
  const SimulationStageTimes& stageTimes() const { return times_; }
  const world::World& world() const { return *world_; }
  const SimulationConfig& config() const { return config_; }

 private:
  void produceOutputs();
  void checkContact();
  void updateSupport();
  void applyFaults(double t_prev_s);
  bool commandRotors();
  void updateBattery();

  SimulationConfig config_;
  std::shared_ptr<const world::World> world_;
  dynamics::VehicleSimulator vehicle_;
  sensors::Lidar lidar_;
  sensors::StateEstimator estimator_;
  sensors::Imu imu_;

  std::uint64_t step_ = 0;
  std::uint64_t steps_per_scan_ = 20;
  std::uint64_t steps_per_battery_ = 20;
  sensors::Estimate estimate_;
  ImuOutput imu_out_;
  Eigen::Vector3d v_prev_W_ = Eigen::Vector3d::Zero();  // true velocity output one step ago
  std::vector<sensors::LidarPoint> scan_;
  std::uint32_t scan_seq_ = 0;
  bool scan_due_ = false;
  bool battery_due_ = false;
  bool in_contact_ = false;
  std::uint64_t collisions_ = 0;
  std::uint64_t rejected_commands_ = 0;
  std::vector<SimEvent> events_;
  std::array<double, 8> commanded_{};   // the last accepted command, before any rotor fault
  dynamics::EnergyState energy_;
  double remaining_J_ = 0.0;            // energy left in the pack, J
  double last_energy_used_J_ = 0.0;
  double capacity_lost_fraction_ = 0.0;
  SimulationStageTimes times_;
};

}  // namespace mcq::sim
