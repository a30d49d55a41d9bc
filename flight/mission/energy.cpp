#include "mission/energy.hpp"

#include <cmath>
#include <limits>

namespace mcq::mission {

double energyPerMetre_J_m(double hover_power_W, const EnergyModelConfig& c) {
  if (!std::isfinite(hover_power_W) || hover_power_W < 0.0 || !(c.return_speed_m_s > 0.0))
    return std::numeric_limits<double>::infinity();
  return hover_power_W / c.return_speed_m_s * (1.0 + c.margin_frac);
}

double energyToHome_J(double path_length_m, double hover_power_W, const EnergyModelConfig& c) {
  if (!std::isfinite(path_length_m) || path_length_m < 0.0)
    return std::numeric_limits<double>::infinity();
  const double per_m = energyPerMetre_J_m(hover_power_W, c);
  if (!std::isfinite(per_m)) return per_m;
  return per_m * path_length_m + hover_power_W * c.landing_time_s;
}

}  // namespace mcq::mission
