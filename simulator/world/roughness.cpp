#include "world/roughness.hpp"

#include <cmath>
#include <random>

namespace mcq::world {

Roughness::Roughness(std::uint64_t seed, double amplitude_m) : amplitude_m_(amplitude_m) {
  // Wavelengths 2.5..12 m: metre-scale bumps, no sub-edge-length detail that the
  // mesh (edge ~0.35 m) could not represent.
  constexpr std::array<double, kWaves> kWavelength_m{2.5, 3.5, 5.0, 7.0, 9.0, 12.0};
  std::mt19937_64 rng(seed ^ 0x9E3779B97F4A7C15ULL);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double sum_lambda = 0.0;
  for (double l : kWavelength_m) sum_lambda += l;
  for (int i = 0; i < kWaves; ++i) {
    // Uniform direction on the sphere.
    const double z = 2.0 * uni(rng) - 1.0;
    const double phi = 2.0 * M_PI * uni(rng);
    const double rxy = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d dir(rxy * std::cos(phi), rxy * std::sin(phi), z);
    k_[i] = dir * (2.0 * M_PI / kWavelength_m[i]);
    phase_[i] = 2.0 * M_PI * uni(rng);
    // Longer waves carry more amplitude (a red spectrum, like real walls).
    weight_[i] = amplitude_m * kWavelength_m[i] / sum_lambda;
    max_slope_ += weight_[i] * k_[i].norm();
  }
}

double Roughness::operator()(const Eigen::Vector3d& p_W) const {
  if (amplitude_m_ == 0.0) return 0.0;
  double n = 0.0;
  for (int i = 0; i < kWaves; ++i) n += weight_[i] * std::sin(k_[i].dot(p_W) + phase_[i]);
  return n;
}

}  // namespace mcq::world
