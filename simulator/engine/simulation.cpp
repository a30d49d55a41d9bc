#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <cstdlib>

namespace mcq::sim {

namespace {
std::uint64_t stepsPer(double period_s, double dt_s) {
  const double n = std::round(period_s / dt_s);
  return n < 1.0 ? 1u : static_cast<std::uint64_t>(n);
}
}  // namespace

Simulation::Simulation(const SimulationConfig& config, std::shared_ptr<const world::World> world)
    : config_(config),
      world_(std::move(world)),
      vehicle_(config.vehicle),
      lidar_(config.lidar, world_->mesh()),
      estimator_(config.estimator),
      imu_(config.imu) {
  steps_per_scan_ = stepsPer(config_.scan_period_s, config_.dt_s);
  steps_per_battery_ = stepsPer(config_.battery_period_s, config_.dt_s);

  // The mission starts landed on the tube floor below the world's start
  // position, facing the start yaw.
  dynamics::RigidBodyState s0;
  s0.p_W = world_->startPosition();
  s0.v_W.setZero();
  s0.w_B.setZero();
  s0.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(world_->startYaw(), Eigen::Vector3d::UnitZ()));
  s0.omega_rad_s.fill(0.0);
  const double gear_m = config_.landing_gear_height_m;
  if (auto floor = world_->floorHeightBelow(s0.p_W)) {
    s0.p_W.z() = *floor + gear_m;
    vehicle_.setSupportHeight(*floor + gear_m);
  }
  vehicle_.reset(s0);
  v_prev_W_ = s0.v_W;
  commanded_ = vehicle_.rotorCommand();
  energy_ = vehicle_.energy();
  remaining_J_ = energy_.soc * energy_.battery_capacity_J;
  last_energy_used_J_ = energy_.energy_used_J;
  applyFaults(-1.0);
  produceOutputs();
}

std::int64_t Simulation::time_ns() const {
  return static_cast<std::int64_t>(step_) * static_cast<std::int64_t>(std::llround(config_.dt_s * 1e9));
}

bool Simulation::applyCommand(const std::array<double, 8>& omega_rad_s) {
  for (double w : omega_rad_s) {
    if (!std::isfinite(w) || w < 0.0) {
      ++rejected_commands_;
      std::ostringstream os;
      os << "rotor command rejected at step " << step_ << ": non-finite or negative speed";
      events_.push_back({time_s(), "command_rejected", os.str(), true});
      return false;
    }
  }
  commanded_ = omega_rad_s;
  return commandRotors();
}

// What the motors reach of the held command: all of it, unless a
// rotor_degradation fault is active.
bool Simulation::commandRotors() {
  if (config_.faults.empty()) return vehicle_.setRotorCommand(commanded_);
  const auto k = config_.faults.rotorSpeedFactors(time_s());
  std::array<double, 8> reached = commanded_;
  for (std::size_t i = 0; i < 8; ++i) reached[i] *= k[i];
  return vehicle_.setRotorCommand(reached);
}

void Simulation::advance() {
  const auto& clock = config_.stopwatch_s;
  const double t_prev = time_s();
  const double c0 = clock ? clock() : 0.0;
  updateSupport();
  vehicle_.step(config_.dt_s);
  ++step_;
  const double c1 = clock ? clock() : 0.0;
  checkContact();
  const double c2 = clock ? clock() : 0.0;
  applyFaults(t_prev);
  const double lidar_before = times_.lidar_s;
  produceOutputs();
  if (clock) {
    times_.dynamics_s += c1 - c0;
    times_.contact_s += c2 - c1;
    times_.outputs_s += clock() - c2 - (times_.lidar_s - lidar_before);
  }
  ++times_.steps;
}

// Faults starting or ending in (t_prev, now] become events; a rotor fault
// that starts or ends changes what the held command reaches.
void Simulation::applyFaults(double t_prev_s) {
  if (config_.faults.empty()) return;
  const double t = time_s();
  bool rotors_changed = false;
  for (const Fault* f : config_.faults.startingIn(t_prev_s, t)) {
    events_.push_back({t, "fault_start", describe(*f), true});
    rotors_changed |= f->kind == FaultKind::RotorDegradation;
  }
  for (const Fault* f : config_.faults.endingIn(t_prev_s, t)) {
    events_.push_back({t, "fault_end", describe(*f), false});
    rotors_changed |= f->kind == FaultKind::RotorDegradation;
  }
  if (rotors_changed) commandRotors();
}

// A lost battery string takes its share of the pack's capacity and of the
// energy left in it (the state of charge of the remaining cells is
// unchanged at that instant); afterwards the smaller pack drains faster.
void Simulation::updateBattery() {
  const auto& e = vehicle_.energy();
  energy_ = e;
  if (config_.faults.empty()) return;
  const double capacity0 = e.battery_capacity_J;
  remaining_J_ -= e.energy_used_J - last_energy_used_J_;
  last_energy_used_J_ = e.energy_used_J;
  const double lost = config_.faults.capacityLostFraction(time_s());
  if (lost > capacity_lost_fraction_) {
    remaining_J_ *= (1.0 - lost) / (1.0 - capacity_lost_fraction_);
    capacity_lost_fraction_ = lost;
  }
  energy_.battery_capacity_J = capacity0 * (1.0 - capacity_lost_fraction_);
  energy_.soc = std::clamp(remaining_J_ / energy_.battery_capacity_J, 0.0, 1.0);
}

void Simulation::produceOutputs() {
  const auto& s = vehicle_.state();
  estimate_ = estimator_.estimate(s.p_W, s.v_W, s.q_WB, s.w_B);
  // The accelerometer's mean over the last step: dead reckoning that adds
  // (q f + g) dt to the velocity then recovers it step by step, up to noise.
  const Eigen::Vector3d a_W = (s.v_W - v_prev_W_) / config_.dt_s;
  imu_out_.q_WB = estimate_.q_WB;
  imu_out_.w_B = estimate_.w_B;
  imu_out_.f_B = imu_.specificForce(a_W, s.q_WB, config_.vehicle.vehicle.atmosphere.g_m_s2);
  // From the velocity this step reported, so a change between steps (the
  // floor's support settling the landed vehicle) is in the next sample too.
  v_prev_W_ = s.v_W;
  if (config_.faults.imuFailed(time_s())) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    imu_out_.q_WB = Eigen::Quaterniond(nan, nan, nan, nan);
    imu_out_.w_B.setConstant(nan);
    imu_out_.f_B.setConstant(nan);
  }
  updateBattery();
  // A pulled lidar takes no scan: the scan sequence (and the clock's
  // announcement of it) does not advance, so the flight is never waited for.
  scan_due_ = (step_ % steps_per_scan_) == 0 && !config_.faults.lidarDropped(time_s());
  battery_due_ = (step_ % steps_per_battery_) == 0;
  if (scan_due_) {
    const Eigen::Isometry3d T_W_B = Eigen::Translation3d(s.p_W) * s.q_WB;
    Eigen::Isometry3d T_B_L = Eigen::Isometry3d::Identity();
    T_B_L.translation() = config_.vehicle.vehicle.p_B_lidar_m;
    const double c0 = config_.stopwatch_s ? config_.stopwatch_s() : 0.0;
    lidar_.scan(T_W_B * T_B_L, scan_);
    if (config_.stopwatch_s) times_.lidar_s += config_.stopwatch_s() - c0;
    ++times_.scans;
    ++scan_seq_;
  }
}

void Simulation::checkContact() {
  const auto& s = vehicle_.state();
  // Resting on the landing gear is landing, not a collision.
  if (vehicle_.landed()) {
    in_contact_ = false;
    return;
  }
  const double r = config_.vehicle.vehicle.bounding_radius_m + config_.collision_margin_m;
  const double d = world_->distanceToSurface(s.p_W, 2.0 * r + 1.0);
  bool contact = d < r || !world_->isFree(s.p_W);
  if (contact && world_->isFree(s.p_W)) {
    // The nearest surface is the ground under the vehicle (within the
    // touchdown cone around straight down), and the vehicle climbs away from
    // it or descends onto it gently (take-off, landing): the legs touch it by
    // design. Arms and rotors are in the horizontal plane, so a wall beside
    // the vehicle is still a collision; a sloped or rounded patch of ground
    // (the boulder the demo starts on) has its nearest point off the vertical.
    const auto floor = world_->floorHeightBelow(s.p_W);
    const auto q = world_->closestSurfacePoint(s.p_W, 2.0 * r + 1.0);
    const Eigen::Vector3d to_q = q ? Eigen::Vector3d(*q - s.p_W) : Eigen::Vector3d::Zero();
    const bool floor_is_nearest =
        floor && q && to_q.z() < 0.0 && -to_q.z() >= std::cos(config_.touchdown_cone_deg * M_PI / 180.0) * to_q.norm();
    const bool gentle = s.v_W.z() > -config_.touchdown_max_vz_m_s &&
                        s.v_W.head<2>().norm() < config_.touchdown_max_vxy_m_s;
    if (floor_is_nearest && gentle && s.p_W.z() - *floor >= config_.landing_gear_height_m - 0.05)
      contact = false;
  }
  if (contact && !in_contact_) {
    ++collisions_;
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os.precision(2);
    os << "bounding sphere touches the surface at (" << s.p_W.x() << ", " << s.p_W.y() << ", "
       << s.p_W.z() << ") m, clearance " << d << " m < " << r << " m, speed " << s.v_W.norm()
       << " m/s";
    events_.push_back({time_s(), "collision", os.str(), true});
  } else if (!contact && in_contact_) {
    events_.push_back({time_s(), "collision_end", "clear of the surface again", false});
  }
  in_contact_ = contact;
}

void Simulation::updateSupport() {
  // The floor under the vehicle carries it when it lands, wherever that is.
  if (auto floor = world_->floorHeightBelow(vehicle_.state().p_W))
    vehicle_.setSupportHeight(*floor + config_.landing_gear_height_m);
}

std::vector<SimEvent> Simulation::takeEvents() {
  std::vector<SimEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace mcq::sim
