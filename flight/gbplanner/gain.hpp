#pragma once
// Volumetric gain of a view point (GBPlanner's ray model, Dang et al. 2020,
// "use_ray_model_for_volumetric_gain"): rays cast from the point over the
// lidar's field of view, each walked cell by cell up to the range or the
// first occupied cell; the gain is the volume of the distinct unknown cells
// they cross. A point sees a frontier when the unknown share of the distinct
// cells crossed is at least frontier_fraction.
#include <cstddef>

#include <Eigen/Core>

#include "gbplanner/map_view.hpp"

namespace mcq::gbplanner {

struct GainConfig {
  double range_m = 30.0;              // lidar range as mapped (mapper max_range_m)
  double v_half_fov_rad = 0.2617993877991494;  // VLP-16: +-15 deg
  double h_fov_rad = 6.283185307179586;        // VLP-16: 360 deg
  double ray_step_rad = 0.17453292519943295;   // 10 deg both ways (published "resolution")
  double frontier_fraction = 0.01;    // published frontier_percentage_threshold
  void validate() const;              // throws std::invalid_argument naming the field
};

struct VolumetricGain {
  std::size_t unknown = 0, free = 0, occupied = 0;  // distinct cells crossed
  double gain_m3 = 0.0;                             // unknown volume in view
  bool frontier = false;
};

// heading_rad: the horizontal direction of the middle of the field of view
// (irrelevant for a 360 deg lidar).
VolumetricGain volumetricGain(MapView& map, const Eigen::Vector3d& p_W, const GainConfig& config,
                              double heading_rad = 0.0);

}  // namespace mcq::gbplanner
