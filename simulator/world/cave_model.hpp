#pragma once
// The analytic cave of a YAML world: a union of tubes, a skylight shaft and
// boulders. Both the mesh builder and World::isFree use it, so the mesh and the
// free-space test agree (up to the mesh's chord error).
//
// Tube i is a "cone-capsule": p is inside when |p - c(s*)| < r(s*) + n(p), with
// s* the projection of p on the axis clamped to [0, L], c(s) the axis point,
// r(s) linear from radius_from to radius_to and n the Roughness. Its ends are
// therefore domes: dead ends are closed, and at junctions the domes fill the
// wedge between tubes that meet at an angle.
// The skylight shaft is a vertical cylinder above the skylight node, open at
// z_top (above the whole cave): rays leaving through it hit nothing.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "world/roughness.hpp"
#include "world/world_spec.hpp"

namespace mcq::world {

struct CaveConfig {
  double shaft_radius_factor{0.7};   // shaft radius / tube radius at the skylight node
  double shaft_min_height_m{15.0};   // shaft top >= skylight node z + this
  double shaft_top_clearance_m{3.0}; // ... and >= highest tube wall + this
  double boulder_radius_min_m{0.3};
  double boulder_radius_max_m{1.2};
  double boulder_max_radius_fraction{0.2};  // of the local tube radius
  double boulder_embed_fraction{0.3};       // of its radius, sunk into the floor
  double boulder_start_clearance_m{2.0};    // no boulder within this of the start
};

struct Tube {
  Eigen::Vector3d a_W, b_W;     // from / to node positions
  double radius_a_m{0}, radius_b_m{0};
  Eigen::Vector3d axis_W;       // unit, a -> b
  Eigen::Vector3d u_W, v_W;     // unit, with axis a right-handed frame
  double length_m{0};
  Eigen::AlignedBox3d box_W;    // contains the tube including roughness
  std::string from_id, to_id;   // node ids (for reports: "j1-j2")

  double radiusAt(double s_m) const { return radius_a_m + (radius_b_m - radius_a_m) * s_m / length_m; }
  double maxRadius() const { return radius_a_m > radius_b_m ? radius_a_m : radius_b_m; }
};

struct Shaft {
  Eigen::Vector2d centre_xy{Eigen::Vector2d::Zero()};
  double radius_m{0};
  double z_bottom_m{0};  // at the skylight node, inside the tube's dome
  double z_top_m{0};     // open to the sky
};

struct Boulder {
  Eigen::Vector3d centre_W{Eigen::Vector3d::Zero()};
  double radius_m{0};
};

class CaveModel {
 public:
  explicit CaveModel(const WorldSpec& spec, const CaveConfig& config = {});

  // Inside the cave air: in a tube or the shaft and not in a boulder.
  bool isFree(const Eigen::Vector3d& p_W) const;
  // In some tube or the shaft, boulders ignored.
  bool inTubes(const Eigen::Vector3d& p_W) const;
  bool inTube(int i, const Eigen::Vector3d& p_W) const { return tubeField(i, p_W) < 0.0; }
  bool inShaft(const Eigen::Vector3d& p_W) const { return shaftField(p_W) < 0.0; }
  bool inBoulder(const Eigen::Vector3d& p_W) const;
  // Above the shaft top: the open sky (neither cave air nor rock).
  bool inSky(const Eigen::Vector3d& p_W) const { return p_W.z() >= shaft_.z_top_m; }

  // Signed "fields": < 0 inside. Units of metres but not Euclidean distances.
  double tubeField(int i, const Eigen::Vector3d& p_W) const;
  double shaftField(const Eigen::Vector3d& p_W) const;

  // Wall radius along a unit direction dir_W from centre c_W, where the smooth
  // radius is r0_m: solves rho = r0 + n(c + rho dir) (contraction, slope < 1).
  double wallRadius(const Eigen::Vector3d& c_W, const Eigen::Vector3d& dir_W, double r0_m) const;

  const std::vector<Tube>& tubes() const { return tubes_; }
  const Shaft& shaft() const { return shaft_; }
  const std::vector<Boulder>& boulders() const { return boulders_; }
  const Roughness& roughness() const { return roughness_; }
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  const CaveConfig& config() const { return config_; }

 private:
  void placeBoulders(const WorldSpec& spec);

  CaveConfig config_;
  Roughness roughness_;
  std::vector<Tube> tubes_;
  Shaft shaft_;
  std::vector<Boulder> boulders_;
  Eigen::AlignedBox3d bounds_;
};

}  // namespace mcq::world
