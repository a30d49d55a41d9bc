#pragma once
// Smooth deterministic wall noise: a seeded sum of a few plane waves in world
// position. Evaluated at the wall point itself, so every tube (and the shaft)
// that passes through a point sees the same value there -- junction walls agree.
#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace mcq::world {

class Roughness {
 public:
  static constexpr int kWaves = 6;

  // amplitude_m = 0 gives an exactly smooth wall.
  Roughness(std::uint64_t seed, double amplitude_m);

  // Radius offset in [-amplitude_m, +amplitude_m].
  double operator()(const Eigen::Vector3d& p_W) const;

  double amplitude_m() const { return amplitude_m_; }
  // Upper bound of |grad| of operator() (m per m); < 1 keeps the wall a graph
  // over each radial line, which the mesh builder relies on.
  double maxSlope() const { return max_slope_; }

 private:
  double amplitude_m_;
  double max_slope_{0.0};
  std::array<Eigen::Vector3d, kWaves> k_{};  // wave vectors, rad/m
  std::array<double, kWaves> phase_{};
  std::array<double, kWaves> weight_{};      // sum of weights = amplitude_m
};

}  // namespace mcq::world
