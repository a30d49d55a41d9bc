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
//   rotation   J dw/dt = tau - w x (J w + [0, 0, sum_i s_i J_r Omega_i])   (with the rotors' gyroscopic term)
//              dq/dt = 1/2 q (x) (0, w)
//   velocity   dv/dt = R(q) [0, 0, T/m] - (c/m) v - [0, 0, g]
// integrated by RK4 in sub-steps of at most max_substep_s.
//
// Tilt observer (only while predicting, at each fix): the fix's velocity minus
// the predicted one, e = v_fix - v, is what a tilt error makes (a tilt phi of
// the thrust direction accelerates the vehicle by A phi x e_z, A = T/m):
//   v += k1 e dt,   q <- exp(k2 dt (e_z x e)) q,   w_B += R(q)' (k3 dt (e_z x e))
// with k1 = 3a, k2 = 3a^2/A, k3 = a^3/A: the horizontal error dynamics
// s^3 + k1 s^2 + A k2 s + A k3 = (s + a)^3, a = observer_bandwidth_rad_s.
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
};

}  // namespace mcq::control
