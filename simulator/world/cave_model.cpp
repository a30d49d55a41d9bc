#include "world/cave_model.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace mcq::world {
namespace {

// Any unit vector perpendicular to a (unit) axis.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d helper =
      std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  return axis.cross(helper).normalized();
}

}  // namespace

CaveModel::CaveModel(const WorldSpec& spec, const CaveConfig& config)
    : config_(config), roughness_(spec.seed, spec.roughness_m) {
  validateWorldGeometry(spec);
  const double a = spec.roughness_m;
  double top_wall_z = -1e300;
  for (const TubeSpec& ts : spec.tubes) {
    Tube t;
    t.a_W = spec.nodes[static_cast<std::size_t>(spec.nodeIndex(ts.from))].pos_W;
    t.b_W = spec.nodes[static_cast<std::size_t>(spec.nodeIndex(ts.to))].pos_W;
    t.radius_a_m = ts.radius_from_m;
    t.radius_b_m = ts.radius_to_m;
    t.from_id = ts.from;
    t.to_id = ts.to;
    t.length_m = (t.b_W - t.a_W).norm();
    t.axis_W = (t.b_W - t.a_W) / t.length_m;
    t.u_W = perpendicular(t.axis_W);
    t.v_W = t.axis_W.cross(t.u_W);
    const Eigen::Vector3d pad_a = Eigen::Vector3d::Constant(t.radius_a_m + a);
    const Eigen::Vector3d pad_b = Eigen::Vector3d::Constant(t.radius_b_m + a);
    t.box_W = Eigen::AlignedBox3d(t.a_W - pad_a, t.a_W + pad_a);
    t.box_W.extend(t.b_W - pad_b);
    t.box_W.extend(t.b_W + pad_b);
    top_wall_z = std::max(top_wall_z, t.box_W.max().z());
    tubes_.push_back(t);
  }

  // Skylight shaft: from the first tube that ends at the skylight node.
  const Eigen::Vector3d& sky = spec.nodes[static_cast<std::size_t>(spec.nodeIndex(spec.skylight))].pos_W;
  double r_sky = 0.0;
  for (const TubeSpec& ts : spec.tubes) {
    if (ts.from == spec.skylight) { r_sky = ts.radius_from_m; break; }
    if (ts.to == spec.skylight) { r_sky = ts.radius_to_m; break; }
  }
  shaft_.centre_xy = sky.head<2>();
  shaft_.radius_m = config_.shaft_radius_factor * r_sky;
  shaft_.z_bottom_m = sky.z();
  shaft_.z_top_m = std::max(sky.z() + config_.shaft_min_height_m, top_wall_z + config_.shaft_top_clearance_m);

  bounds_.setEmpty();
  for (const Tube& t : tubes_) bounds_.extend(t.box_W);
  const double rs = shaft_.radius_m + a;
  bounds_.extend(Eigen::Vector3d(sky.x() - rs, sky.y() - rs, shaft_.z_bottom_m));
  bounds_.extend(Eigen::Vector3d(sky.x() + rs, sky.y() + rs, shaft_.z_top_m));

  placeBoulders(spec);
}

double CaveModel::tubeField(int i, const Eigen::Vector3d& p_W) const {
  const Tube& t = tubes_[static_cast<std::size_t>(i)];
  const Eigen::Vector3d ap = p_W - t.a_W;
  const double s = std::clamp(ap.dot(t.axis_W), 0.0, t.length_m);
  const double d = (ap - s * t.axis_W).norm();
  const double r = t.radiusAt(s);
  const double amp = roughness_.amplitude_m();
  // Cheap early outs: the noise is bounded by its amplitude.
  if (d > r + amp) return d - r - amp;
  if (d < r - amp) return d - r + amp;
  return d - r - roughness_(p_W);
}

double CaveModel::shaftField(const Eigen::Vector3d& p_W) const {
  if (p_W.z() < shaft_.z_bottom_m || p_W.z() > shaft_.z_top_m) return 1.0;
  const double d = (p_W.head<2>() - shaft_.centre_xy).norm();
  return d - shaft_.radius_m - roughness_(p_W);
}

bool CaveModel::inBoulder(const Eigen::Vector3d& p_W) const {
  for (const Boulder& b : boulders_)
    if ((p_W - b.centre_W).squaredNorm() < b.radius_m * b.radius_m) return true;
  return false;
}

bool CaveModel::inTubes(const Eigen::Vector3d& p_W) const {
  for (int i = 0; i < static_cast<int>(tubes_.size()); ++i) {
    if (!tubes_[static_cast<std::size_t>(i)].box_W.contains(p_W)) continue;
    if (inTube(i, p_W)) return true;
  }
  return inShaft(p_W);
}

bool CaveModel::isFree(const Eigen::Vector3d& p_W) const { return inTubes(p_W) && !inBoulder(p_W); }

double CaveModel::wallRadius(const Eigen::Vector3d& c_W, const Eigen::Vector3d& dir_W, double r0_m) const {
  double rho = r0_m;
  if (roughness_.amplitude_m() == 0.0) return rho;
  // Fixed-point iteration; its contraction factor is the noise slope (< 0.6
  // for the validated roughness <= 0.6 m), so it converges in a few steps.
  for (int k = 0; k < 40; ++k) {
    const double next = r0_m + roughness_(c_W + rho * dir_W);
    const bool done = std::abs(next - rho) < 1e-6;
    rho = next;
    if (done) break;
  }
  return rho;
}

void CaveModel::placeBoulders(const WorldSpec& spec) {
  if (spec.boulders <= 0) return;
  std::mt19937_64 rng(spec.seed * 0x2545F4914F6CDD1DULL + 17);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> cum;
  double total = 0.0;
  for (const Tube& t : tubes_) cum.push_back(total += t.length_m);
  const int max_attempts = spec.boulders * 20;
  for (int attempt = 0; attempt < max_attempts && static_cast<int>(boulders_.size()) < spec.boulders; ++attempt) {
    // A tube by length, a station away from its ends (they are junctions,
    // dead ends or the skylight).
    const double pick = uni(rng) * total;
    const std::size_t ti = static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), pick) - cum.begin());
    const Tube& t = tubes_[std::min(ti, tubes_.size() - 1)];
    const double s = t.length_m * (0.1 + 0.8 * uni(rng));
    const double r_tube = t.radiusAt(s);
    const double r_max = std::min(config_.boulder_radius_max_m, config_.boulder_max_radius_fraction * r_tube);
    const double r_b = config_.boulder_radius_min_m + (std::max(r_max, config_.boulder_radius_min_m) -
                                                       config_.boulder_radius_min_m) * uni(rng);
    // The floor: the lowest wall line, spread a little sideways (+-25 deg).
    Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
    down -= down.dot(t.axis_W) * t.axis_W;
    if (down.norm() < 1e-6) down = t.u_W;
    down.normalize();
    const double side = (uni(rng) - 0.5) * (50.0 * M_PI / 180.0);
    const Eigen::Vector3d dir = Eigen::AngleAxisd(side, t.axis_W) * down;
    const Eigen::Vector3d c = t.a_W + s * t.axis_W;
    const double rho = wallRadius(c, dir, r_tube);
    const Eigen::Vector3d centre = c + (rho - (1.0 - config_.boulder_embed_fraction) * r_b) * dir;
    if ((centre - spec.start_pos_W).norm() < r_b + config_.boulder_start_clearance_m) continue;
    boulders_.push_back({centre, r_b});
  }
}

}  // namespace mcq::world
