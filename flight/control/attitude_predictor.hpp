#pragma once
// Attitude without an IMU: the last resort when the IMU fails (docs/control.md,
// "Losing the IMU"). The flight computer still knows the last good attitude and
// body rate, the rotor speeds it commands, the vehicle model and, when only the
// IMU failed, the navigation fixes' velocity. From the last good IMU sample the
// predictor integrates the vehicle's rigid-body model driven by the commanded
// rotor speeds, so the attitude loop keeps running on the prediction; an
// observer on the fixes' velocity corrects its tilt and roll/pitch rate.
//
// Model (the simulator's, docs/dynamics.md; paper Eq. 1 for the wrench):
//   motors     dOmega_i/dt = (Omega_cmd,i - Omega_i) / tau_m    (exact exponential per step)
//   wrench     [T, tau_x, tau_y]' = rows 1-3 of A(Omega^2)        (paper Eq. 1)
//              tau_z = sum_i -s_i (K_D Omega_i^2 + J_r dOmega_i/dt)  (row 4 plus the rotors'
//              reaction torque; s_i = -A(4,i) / K_D = +1 for odd rotors 1, 3, 5, 7)
//   rotation   J dw/dt = tau - w x (J w + [0, 0, sum_i s_i J_r Omega_i]) + J d_B
//              (the rotors' gyroscopic term; d_B an angular-acceleration bias, below)
//              dq/dt = 1/2 q (x) (0, w)
//   velocity   dv/dt = R(q) [0, 0, T/m] - (c/m) v - [0, 0, g]
// integrated by RK4 in sub-steps of at most max_substep_s.
//
// Bias learnt while the IMU works: what the model misses of the vehicle's
// angular acceleration (a weak rotor, a centre of mass off the axis). At each
// good IMU sample the model has carried the previous sample's rate over the
// step; the measured rate minus that, r, updates d_B += r / bias_time_s (a
// low-pass of r/dt with time constant bias_time_s), |d_B| <= max_bias.
//
// Tilt observer (only while predicting, at each fix): the fix's velocity minus
// the predicted one, e = v_fix - v, is what a tilt error makes (a tilt phi of
// the thrust direction accelerates the vehicle by A phi x e_z, A = T/m). With
// c = e_z x e:
//   v += k1 e dt,   q <- exp(k2 dt c) q,   w_B += R(q)' k3 dt c
// k1 = 3a, k2 = 3a^2/A, k3 = a^3/A: the horizontal error dynamics
// s^3 + k1 s^2 + A k2 s + A k3 = (s + a)^3, a = observer_bandwidth_rad_s.
// (A fourth state for d_B, (s + a)^4, was tried: it diverged after 10-30 s in
// the same test, so d_B is learnt from the IMU only.)
// Yaw is not observable from velocity and is left to the model.
//
// Pure: time comes with every call (t_s), no clock. Samples must come in time
// order; older ones are ignored (return false). Non-finite input throws
// ControlInputError naming the field.
#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "control/inertial_navigator.hpp"
#include "control/vehicle_config.hpp"

namespace mcq::control {

struct AttitudePredictorConfig {
  VehicleConfig vehicle;                  // mass, K_T, K_D, d, J, tau_m, J_r, drag, g
  double observer_bandwidth_rad_s = 1.5;  // a above; 0 = prediction from the model only
  // Learning d_B from the IMU; 0 = no bias. With 5 s the yaw is 0.04-0.06 rad
  // off after 30 s without an IMU and a 3 % weak rotor is still learnt
  // (test_control_attitude_predictor_sim); 1 s (tried with a fourth observer
  // state) drifted much further, 10-20 s learnt the weak rotor worse.
  double bias_time_s = 5.0;
  double max_bias_rad_s2 = 5.0;           // |d_B| bound per axis
  double max_substep_s = 0.001;           // RK4 sub-step
};

struct AttitudePrediction {
  double t_s = 0.0;
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // the model's velocity (observer state)
  bool predicted = false;    // false: the newest IMU sample itself
  double since_imu_s = 0.0;  // t_s - the last good IMU sample's time
};

class AttitudePredictor {
 public:
  using Config = AttitudePredictorConfig;
  // Throws ControlConfigError naming the field for a bad value.
  explicit AttitudePredictor(const Config& config = {});

  // A good IMU sample: the prediction restarts from its attitude and rate.
  bool onImu(const ImuReading& imu);
  // A navigation fix: its velocity sets the model's velocity (IMU fresh) or
  // drives the tilt observer (predicting).
  bool onFix(const NavigationFix& fix);
  // The rotor speeds sent at t_s, held until the next command (the motors'
  // zero-order hold). Clamped to [omega_min, omega_max] like the ESCs do.
  bool onCommand(double t_s, const std::array<double, 8>& omega_cmd_rad_s);

  // An IMU sample and a command have been had: there is something to predict from.
  bool valid() const { return have_imu_ && have_command_; }
  // The prediction carried to t_s (>= the last input's time; an earlier t_s
  // gives the state at the last input).
  AttitudePrediction predict(double t_s);
  // The model's rotor speeds now (the commanded ones after the motor lag).
  const std::array<double, 8>& rotorSpeeds() const { return omega_; }
  const Config& config() const { return config_; }
  // Tilt and rate corrections the observer applied (sums of |step|, rad and rad/s).
  double tiltCorrected_rad() const { return tilt_corrected_rad_; }
  // The angular-acceleration bias d_B (rad/s^2, body axes).
  const Eigen::Vector3d& bias_B() const { return bias_B_; }

 private:
  struct Body {
    Eigen::Quaterniond q;
    Eigen::Vector3d w, v;
  };
  void advanceTo(double t_s);
  void step(double h_s);
  Body derivative(const Body& b, const std::array<double, 8>& omega,
                  const std::array<double, 8>& omega_dot) const;

  Config config_;
  Eigen::Vector3d J_, J_inv_;
  std::array<double, 8> spin_{};  // s_i
  bool have_imu_ = false, have_command_ = false, have_fix_ = false;
  double t_s_ = 0.0, imu_t_s_ = 0.0, fix_t_s_ = 0.0;
  Body body_{Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 8> omega_{}, cmd_{};
  double tilt_corrected_rad_ = 0.0;
  Eigen::Vector3d bias_B_ = Eigen::Vector3d::Zero();
};

}  // namespace mcq::control
