#pragma once
// Energy needed to fly home (the energy-aware return, docs/mission.md
// "Energy to home"):
//   E_home = P * (L / v) * (1 + margin) + P * (t_turn + t_land)
// with L the planner's path length home, P the electrical power the vehicle
// draws in cruise and v the speed it flies home. Slow forward flight of a
// multirotor costs about hover power (induced power falls a little with
// speed, profile and parasitic power grow; the simulator's model,
// docs/vehicle.md section 6), so P and v are measured in flight by
// ReturnEnergyEstimator (the power low-passed, the speed while following a
// path) rather than assumed: the demo's fixed 0.8 m/s, 30 % margin and
// instantaneous power sample made the estimate 2.1x what the way home cost.
// The margin covers what the measured averages miss: detours of the replanned
// path, slower tracking on the way home, model error.
namespace mcq::mission {

struct EnergyModelConfig {
  double return_speed_m_s = 0.8;  // v: speed flown home, m/s (ReturnEnergyEstimator sets it)
  double margin_frac = 0.15;      // stated safety margin on the cruise energy
  double landing_time_s = 10.0;   // descent + touchdown at about cruise power, s (measured 4.5-5.1 s)
  // Stopping and turning round to fly home: a half turn at the yaw reference's
  // 0.5 rad/s is 6.3 s at about cruise power with no progress home (measured:
  // 5 s of the 14 s way home in the battery-cell-loss scenario).
  double turn_time_s = 6.5;
};

// Energy to fly a path of path_length_m home and land, J. Negative or
// non-finite inputs give +infinity (unknown => assume we cannot make it).
double energyToHome_J(double path_length_m, double power_W, const EnergyModelConfig& config = {});

// Energy per metre of return flight at the configured speed, J/m.
double energyPerMetre_J_m(double power_W, const EnergyModelConfig& config = {});

// Measures P and v of the model in flight. Time is an argument (no clock).
struct ReturnEnergyConfig {
  EnergyModelConfig model;        // margin and landing time (return_speed_m_s is replaced)
  double power_tau_s = 20.0;      // low-pass of the electrical power: a 2 s climb or yaw
                                  // manoeuvre (demo: 338 W at the trigger, 205 W mean) must not price the way home
  double speed_tau_s = 30.0;      // low-pass of the speed while following a path
  double initial_speed_frac = 0.85;  // v before any path was followed, of the plan speed
                                     // (measured: 0.79 of 0.8 m/s in the demo, 0.84 of 1.0 in the long tube)
  double min_speed_frac = 0.5;    // v is kept in [min_speed_frac, 1] x plan speed
};

// Exponentially weighted time average with its start-up bias removed: each
// sample weighs by the time since the previous one (weight 1 - exp(-dt/tau)),
// normalised by the total weight, so the first sample (e.g. 10 W of
// avionics before the rotors spin up) does not stand for the first tau
// seconds. Time is an argument.
class TimeAverage {
 public:
  explicit TimeAverage(double tau_s) : tau_s_(tau_s) {}
  // dt_s: the time the sample stands for (since the previous one), s.
  void add(double x, double dt_s);
  bool valid() const { return weight_ > 1e-9; }
  double value() const { return valid() ? sum_ / weight_ : -1.0; }
  void reset() { sum_ = weight_ = 0.0; }
  // For a checkpoint: the decayed sum and weight, and an average put back.
  double sum() const { return sum_; }
  double weight() const { return weight_; }
  void restore(double sum, double weight) {
    sum_ = sum;
    weight_ = weight;
  }

 private:
  double tau_s_;
  double sum_ = 0.0;     // weighted sum (decayed)
  double weight_ = 0.0;  // total weight (decayed), -> 1 after a few tau
};

// What ReturnEnergyEstimator has measured, for a checkpoint.
struct ReturnEnergyState {
  double plan_speed_m_s = 0.8;
  double power_sum = 0.0, power_weight = 0.0;
  double speed_sum = 0.0, speed_weight = 0.0;
  double power_t_s = 0.0, speed_t_s = 0.0;
  bool has_power_t = false, has_speed_t = false;
};

class ReturnEnergyEstimator {
 public:
  explicit ReturnEnergyEstimator(ReturnEnergyConfig config = {});
  // The plan's speed limit (what the controller flies at most), m/s.
  void setPlanSpeed(double max_speed_m_s);
  // One sample: battery power, W; the vehicle's speed, m/s; following: it is
  // flying a planned path (explore, re-position, homing), so the speed
  // sample is what the way home will be flown at. Bad samples are skipped.
  void update(double t_s, double power_W, double speed_m_s, bool following);
  void reset();

  double power_W() const { return power_.value(); }  // low-passed; < 0 before any sample
  double returnSpeed_m_s() const;                    // v used by energyToHome_J
  EnergyModelConfig model() const;                   // with v set
  // E_home for the path length; +infinity before any power sample.
  double energyToHome_J(double path_length_m) const;

  ReturnEnergyState state() const;
  void restore(const ReturnEnergyState& s);

 private:
  ReturnEnergyConfig config_;
  double plan_speed_m_s_ = 0.8;
  TimeAverage power_;
  TimeAverage speed_;
  double power_t_s_ = 0.0;   // time of the last power sample
  double speed_t_s_ = 0.0;   // time of the last speed sample while following
  bool has_power_t_ = false;
  bool has_speed_t_ = false;  // false also after a break in following
};

}  // namespace mcq::mission
