#pragma once
// The state the control loop flies on, from the two sources a flight computer
// has: the navigation estimate (position, velocity from VIO/LIO, which can be
// lost) and the IMU with its AHRS (attitude, body rate, specific force, every
// step). Attitude and rate always come from the IMU, so the attitude loop
// never depends on the navigation estimate. Position and velocity are the
// newest fix, carried to the IMU sample's time by inertial dead reckoning;
// once the fix is older than its deadline the state is flagged dead-reckoned
// (the supervisor's failsafe) and the fix is not used any more. When fixes
// return, the dead-reckoned error is faded out instead of jumped.
//
// Dead reckoning, per IMU sample over (t_prev, t]:
//   a_W = R(q_WB) f_B + g_W,  v += a_W dt,  p += (v_prev + v) dt / 2
// (f_B: the accelerometer's mean specific force over the step).
// Pure: time comes with the samples; no clock.
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mcq::control {

struct ImuReading {
  double t_s = 0.0;
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // AHRS attitude
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();             // gyro, rad/s
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();             // specific force, m/s^2
};

struct NavigationFix {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
};

struct InertialNavigatorConfig {
  double gravity_m_s2 = 3.721;   // must be the vehicle's (Mars)
  double fix_deadline_s = 0.05;  // a fix older than this at an IMU sample's time is not used
  double blend_time_s = 1.0;     // a dead-reckoned error fades out linearly over this once fixes return
  double max_imu_gap_s = 0.1;    // a longer gap between IMU samples cannot be integrated across
};

struct NavigationState {
  double t_s = 0.0;  // the newest IMU sample's time
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  bool dead_reckoned = false;  // the newest fix is older than the deadline
  double fix_age_s = 0.0;      // t_s - the newest used fix's time
};

class InertialNavigator {
 public:
  using Config = InertialNavigatorConfig;
  // Throws ControlConfigError naming the field unless every value is > 0 and finite.
  explicit InertialNavigator(const Config& config = {});

  // A navigation fix (already validated). One older than the last one taken,
  // or older than the deadline at the navigator's time, is ignored (returns
  // false); a fix ahead of the IMU waits for the IMU sample that reaches it.
  bool onFix(const NavigationFix& fix);
  // One IMU sample, in time order (older or repeated samples are ignored and
  // return false). Samples before the first fix only set the attitude.
  bool onImu(const ImuReading& imu);

  // A state to fly on: a fix was taken and the IMU has been continuous since.
  bool valid() const { return valid_; }
  // The state at the newest IMU sample (meaningful if valid()).
  NavigationState state() const;
  const Config& config() const { return config_; }
  std::uint64_t ignoredFixes() const { return ignored_fixes_; }
  // At the last return of fixes after a loss: the dead-reckoned position minus
  // the fix's (the drift of that loss), the error that is being faded out.
  const Eigen::Vector3d& lastCorrection_W() const { return off_p_; }

 private:
  void propagate(const Eigen::Vector3d& a_W, double dt_s);
  void anchor(const NavigationFix& fix);
  double blendWeight() const;

  Config config_;
  bool have_imu_ = false, valid_ = false;
  ImuReading imu_;                                // newest IMU sample
  Eigen::Vector3d a_W_ = Eigen::Vector3d::Zero(); // its acceleration in W
  Eigen::Vector3d p_W_ = Eigen::Vector3d::Zero(), v_W_ = Eigen::Vector3d::Zero();  // at imu_.t_s
  double fix_t_s_ = 0.0;                          // the newest used fix's time
  bool fix_pending_ = false;
  NavigationFix pending_;
  // Fade-out of the dead-reckoned error after a loss: added to (p, v), weight
  // 1 at blend_t0_s_, 0 after blend_time_s.
  Eigen::Vector3d off_p_ = Eigen::Vector3d::Zero(), off_v_ = Eigen::Vector3d::Zero();
  double blend_t0_s_ = 0.0;
  bool blending_ = false;
  std::uint64_t ignored_fixes_ = 0;
};

}  // namespace mcq::control
