#pragma once
// Rate-limited heading tracking. Yaw is handled outside the NMPC because turning costs
// energy on the MCQ (yaw torque comes only from the rotor drag differential, Eq. 1 row 4).
namespace mcq::control {

struct YawReferenceConfig {
  double max_rate_rad_s = 0.5;
  double max_accel_rad_s2 = 1.0;
};

struct YawSetpoint {
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
};

class YawReference {
 public:
  explicit YawReference(YawReferenceConfig config = {});
  void reset(double yaw_rad);
  // Moves the setpoint toward target_yaw_rad along the shortest way round.
  YawSetpoint update(double target_yaw_rad, double dt_s);
  const YawSetpoint& setpoint() const { return sp_; }

 private:
  YawReferenceConfig config_;
  YawSetpoint sp_;
};

double wrapAngle(double a_rad);  // to (-pi, pi]

}  // namespace mcq::control
