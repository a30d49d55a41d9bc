#include "control/vehicle_config.hpp"

namespace mcq::control {

AllocationMatrix allocationMatrix(const VehicleConfig& v) {
  const double kt = v.thrust_coeff_N_s2;
  const double dkt = v.arm_length_m * kt;
  const double kd = v.drag_torque_coeff_Nm_s2;
  AllocationMatrix a;
  // paper Eq. 1, row by row
  a << kt, kt, kt, kt, kt, kt, kt, kt,
       0, 0, dkt, dkt, 0, 0, -dkt, -dkt,
       dkt, dkt, 0, 0, -dkt, -dkt, 0, 0,
       -kd, kd, -kd, kd, -kd, kd, -kd, kd;
  return a;
}

}  // namespace mcq::control
