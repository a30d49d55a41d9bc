// Identification of the NMPC's first-order roll/pitch model (paper Eq. 4c-d) from step
// responses of OUR attitude loop flying the simulator's dynamics. Prints the fit; the
// NmpcModelConfig defaults are these numbers (docs/control.md, "Identification").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "control/nmpc_model.hpp"
#include "sim_harness.hpp"

using namespace mcq::control;
using namespace mcq::control::testing_support;
using mcq::dynamics::VehicleSimulator;

namespace {

struct Fit {
  double gain = 0, tau_s = 0, r2 = 0;
};

// Holds altitude-neutral thrust and steps roll (axis 0) or pitch (axis 1) by amp_rad;
// samples the angle every dt_s = 0.05 s and fits the Euler model
// x_{k+1} = x_k + dt/tau (K u - x_k) (paper Eq. 4c-d).
Fit identify(int axis, double amp_rad, std::vector<double>* trace = nullptr) {
  VehicleSimulator::Config sc;
  VehicleSimulator sim(sc);
  sim.reset(hoverState(Eigen::Vector3d(0, 0, 50), sc.vehicle));
  const VehicleConfig v = vehicleFromSim(sc.vehicle);
  AttitudeControllerConfig ac;
  ac.vehicle = v;
  AttitudeController att(ac);
  Mixer mixer(MixerConfig{v});
  const double dt_in = 0.005, dt_s = 0.05;
  const int per = 10;
  std::vector<double> x, u;
  for (int i = 0; i < 400; ++i) {  // 2 s: 0.25 s level, then the step
    const double t = i * dt_in;
    AttitudeSetpoint sp;
    const double cmd = t >= 0.25 ? amp_rad : 0.0;
    // Tilt-compensated thrust keeps the vehicle from sinking; the NMPC's T is along body z.
    sp.thrust_m_s2 = v.gravity_m_s2 / std::cos(cmd);
    (axis == 0 ? sp.roll_rad : sp.pitch_rad) = cmd;
    const auto& st = sim.state();
    if (i % per == 0) {
      const Eigen::Vector3d e = eulerFromQuaternion(st.q_WB);
      x.push_back(e(axis));
      u.push_back(cmd);
      if (trace) trace->push_back(e(axis));
    }
    const Wrench w = att.update(sp, st.q_WB, st.w_B, dt_in);
    sim.setRotorCommand(mixer.mix(w).omega_rad_s);
    sim.step(dt_in);
  }
  // K from the steady state (last 0.5 s); tau by a 1-D search minimising the squared
  // error between the Euler-discretised model at dt = 0.05 s (exactly what the NMPC
  // predicts) and the samples. The attitude loop's short dead time (motor lag) is
  // absorbed into tau.
  Fit f;
  const size_t n = x.size();
  double ss = 0.0;
  for (size_t k = n - 10; k < n; ++k) ss += x[k] / 10.0;
  f.gain = ss / amp_rad;
  double best = 1e300;
  for (double tau = 0.05; tau <= 1.0; tau += 0.001) {
    double xm = 0.0, sse = 0.0;
    for (size_t k = 0; k < n; ++k) {
      sse += (x[k] - xm) * (x[k] - xm);
      xm += dt_s / tau * (f.gain * u[k] - xm);  // paper Eq. 4c, forward Euler
    }
    if (sse < best) {
      best = sse;
      f.tau_s = tau;
    }
  }
  double mean = 0.0, var = 0.0;
  for (double xi : x) mean += xi / static_cast<double>(n);
  for (double xi : x) var += (xi - mean) * (xi - mean);
  f.r2 = 1.0 - best / var;
  return f;
}

}  // namespace

TEST(ControlIdentification, FirstOrderFitOfAttitudeLoopMatchesNmpcDefaults) {
  const NmpcModelConfig defaults;
  double sum_tau[2] = {0, 0}, sum_k[2] = {0, 0};
  const double amps[] = {0.05, 0.1, 0.2, -0.15};
  for (int axis = 0; axis < 2; ++axis) {
    for (double amp : amps) {
      const Fit f = identify(axis, amp);
      std::printf("axis %s step %+.2f rad: K = %.3f  tau = %.3f s  R^2 = %.4f\n",
                  axis == 0 ? "roll " : "pitch", amp, f.gain, f.tau_s, f.r2);
      EXPECT_GT(f.r2, 0.94);  // the residual is the ~0.05 s dead time of the motors
      sum_tau[axis] += f.tau_s / 4;
      sum_k[axis] += f.gain / 4;
    }
  }
  std::printf("mean: K_phi = %.3f tau_phi = %.3f s; K_theta = %.3f tau_theta = %.3f s\n",
              sum_k[0], sum_tau[0], sum_k[1], sum_tau[1]);
  // The defaults used by the NMPC are the identified values (within 5 %).
  EXPECT_NEAR(defaults.gain_roll, sum_k[0], 0.05 * sum_k[0]);
  EXPECT_NEAR(defaults.gain_pitch, sum_k[1], 0.05 * sum_k[1]);
  EXPECT_NEAR(defaults.tau_roll_s, sum_tau[0], 0.05 * sum_tau[0]);
  EXPECT_NEAR(defaults.tau_pitch_s, sum_tau[1], 0.05 * sum_tau[1]);
}
