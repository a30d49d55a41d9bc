#pragma once
// Energy needed to fly home: a per-metre model from hover power. A small
// multirotor in slow forward flight needs about hover power (induced power
// falls a little with speed, profile/parasitic power grows), so
//   E_home = P_hover * (L / v) * (1 + margin) + P_hover * t_land
// with L the path length home and v the return speed. The margin covers
// detours of the replanned path, wind-free but imperfect tracking and model error.
namespace mcq::mission {

struct EnergyModelConfig {
  double return_speed_m_s = 0.8;  // speed flown home (plan max speed is typical), m/s
  double margin_frac = 0.3;       // multiplicative margin on the cruise energy
  double landing_time_s = 15.0;   // descent + touchdown at about hover power, s
};

// Energy to fly a path of path_length_m home and land, J. Negative or
// non-finite inputs give +infinity (unknown => assume we cannot make it).
double energyToHome_J(double path_length_m, double hover_power_W,
                      const EnergyModelConfig& config = {});

// Energy per metre of return flight at the configured speed, J/m.
double energyPerMetre_J_m(double hover_power_W, const EnergyModelConfig& config = {});

}  // namespace mcq::mission
