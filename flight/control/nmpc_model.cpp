#include "control/nmpc_model.hpp"

#include <cmath>

namespace mcq::control {

NmpcState predictStep(const NmpcModelConfig& m, const NmpcState& x, const NmpcInput& u) {
  const double cphi = std::cos(x(6)), sphi = std::sin(x(6));
  const double cth = std::cos(x(7)), sth = std::sin(x(7));
  const double dt = m.dt_s;
  NmpcState xn;
  // paper Eq. 4a: p' = v
  xn.segment<3>(0) = x.segment<3>(0) + dt * x.segment<3>(3);
  // paper Eq. 4b: v' = R(phi,theta) [0 0 T]' - [0 0 g]' - A v, R = R_y(theta) R_x(phi)
  xn(3) = x(3) + dt * (u(0) * sth * cphi - m.drag_1_s(0) * x(3));
  xn(4) = x(4) + dt * (-u(0) * sphi - m.drag_1_s(1) * x(4));
  xn(5) = x(5) + dt * (u(0) * cth * cphi - m.gravity_m_s2 - m.drag_1_s(2) * x(5));
  // paper Eq. 4c-d: first-order closed-loop roll and pitch
  xn(6) = x(6) + dt / m.tau_roll_s * (m.gain_roll * u(1) - x(6));
  xn(7) = x(7) + dt / m.tau_pitch_s * (m.gain_pitch * u(2) - x(7));
  return xn;
}

}  // namespace mcq::control
