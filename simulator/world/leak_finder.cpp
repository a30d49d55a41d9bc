#include "world/leak_finder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>

namespace mcq::world {
namespace {

struct Node {
  Eigen::Vector3d pos_W;
  int tubes{0};
  double max_radius_m{0.0};
};

// Nodes by id, from the tubes' ends (the model keeps no node list).
std::map<std::string, Node> nodesOf(const CaveModel& m) {
  std::map<std::string, Node> nodes;
  for (const Tube& t : m.tubes()) {
    for (int end = 0; end < 2; ++end) {
      Node& n = nodes[end == 0 ? t.from_id : t.to_id];
      n.pos_W = end == 0 ? t.a_W : t.b_W;
      ++n.tubes;
      n.max_radius_m = std::max(n.max_radius_m, end == 0 ? t.radius_a_m : t.radius_b_m);
    }
  }
  return nodes;
}

const CaveModel& modelOf(const World& w) {
  if (w.caveModel() == nullptr) throw WorldError("leak finder: '" + w.name() + "' is a mesh world (needs a YAML world)");
  return *w.caveModel();
}

// Rock by the analytic model, not the open sky above the shaft.
bool inRock(const CaveModel& m, const Eigen::Vector3d& p) { return !m.isFree(p) && !m.inSky(p); }


// The leak along one ray, if any: march to the first mesh hit and look for
// rock deeper than depth_m from every triangle; the exit is where the ray's
// last stretch of air before it ends (bisected to 1 mm).
std::optional<Leak> traceRay(const World& w, const CaveModel& m, const std::map<std::string, Node>& nodes,
                             const Eigen::Vector3d& p, const Eigen::Vector3d& d, double step_m, double depth_m,
                             double max_range_m) {
  const double t_hit = w.castRay(p, d, max_range_m).value_or(max_range_m);
  double t_free = 0.0;  // last sample in the air (or sky)
  for (double t = step_m; t < t_hit; t += step_m) {
    const Eigen::Vector3d q = p + t * d;
    if (!inRock(m, q)) {
      t_free = t;
      continue;
    }
    if (w.distanceToSurface(q, depth_m + 0.1) <= depth_m) continue;
    Leak leak;
    leak.origin_W = p;
    leak.dir_W = d;
    leak.t_hit_m = t_hit;
    double lo = t_free, hi = t;  // air at lo, rock at hi
    while (hi - lo > 1e-3) {
      const double mid = 0.5 * (lo + hi);
      (inRock(m, p + mid * d) ? hi : lo) = mid;
    }
    leak.t_exit_m = hi;
    leak.exit_W = p + hi * d;
    leak.gap_m = w.distanceToSurface(leak.exit_W, 5.0);
    leak.surfaces = surfacesNear(m, leak.exit_W, 0.3);
    double best = 1e300;
    for (const auto& [id, n] : nodes) {
      const double dist = (n.pos_W - leak.exit_W).norm();
      if (dist < best) {
        best = dist;
        char buf[64];
        std::snprintf(buf, sizeof buf, " (%.1f m)", dist);
        leak.near_node = id + buf;
      }
    }
    return leak;
  }
  return std::nullopt;
}

}  // namespace

std::vector<SurfaceNear> surfacesNear(const CaveModel& m, const Eigen::Vector3d& p, double tol_m) {
  std::vector<SurfaceNear> out;
  const auto& tubes = m.tubes();
  for (int i = 0; i < static_cast<int>(tubes.size()); ++i) {
    const double f = m.tubeField(i, p);
    if (std::abs(f) <= tol_m) {
      const Tube& t = tubes[static_cast<std::size_t>(i)];
      out.push_back({t.from_id + "-" + t.to_id, f});
    }
  }
  const double fs = m.shaftField(p);
  if (std::abs(fs) <= tol_m) out.push_back({"shaft", fs});
  const auto& bs = m.boulders();
  for (std::size_t k = 0; k < bs.size(); ++k) {
    // Boulders are rock: < 0 outside them (in the air), like the tubes' fields.
    const double f = bs[k].radius_m - (p - bs[k].centre_W).norm();
    if (std::abs(f) <= tol_m) out.push_back({"boulder " + std::to_string(k), f});
  }
  std::sort(out.begin(), out.end(),
            [](const SurfaceNear& a, const SurfaceNear& b) { return std::abs(a.field_m) < std::abs(b.field_m); });
  return out;
}

LeakReport findLeaks(const World& w, const LeakProbe& probe) { return findLeaks(w, modelOf(w), probe); }

LeakReport findLeaks(const World& w, const CaveModel& m, const LeakProbe& probe) {
  if (probe.origins <= 0 || probe.rays_each <= 0) throw WorldError("leak probe: origins and rays_each must be > 0");
  if (!(probe.step_m > 0.0) || !(probe.max_range_m > 0.0) || !(probe.depth_m > 0.0))
    throw WorldError("leak probe: step_m, max_range_m and depth_m must be > 0");
  const auto nodes = nodesOf(m);
  std::mt19937_64 rng(probe.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const bool in_ball = probe.radius_m > 0.0;
  const Eigen::AlignedBox3d box =
      in_ball ? Eigen::AlignedBox3d(probe.centre_W - Eigen::Vector3d::Constant(probe.radius_m),
                                    probe.centre_W + Eigen::Vector3d::Constant(probe.radius_m))
              : w.bounds();
  auto drawOrigin = [&]() {
    for (int attempt = 0; attempt < 10000; ++attempt) {
      const Eigen::Vector3d p =
          box.min() + (box.max() - box.min()).cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng)));
      if (in_ball && (p - probe.centre_W).norm() > probe.radius_m) continue;
      if (!m.isFree(p) || w.distanceToSurface(p, probe.min_clearance_m + 1.0) < probe.min_clearance_m) continue;
      return p;
    }
    throw WorldError("leak probe '" + probe.label + "': no free origin with " + std::to_string(probe.min_clearance_m) +
                     " m clearance found in 10,000 draws");
  };
  LeakReport report;
  report.label = probe.label;
  for (int o = 0; o < probe.origins; ++o) {
    const Eigen::Vector3d p = drawOrigin();
    for (int k = 0; k < probe.rays_each; ++k) {
      const double z = 2.0 * u01(rng) - 1.0, phi = 2.0 * M_PI * u01(rng);
      const double s = std::sqrt(1.0 - z * z);
      const Eigen::Vector3d d(s * std::cos(phi), s * std::sin(phi), z);
      ++report.rays;
      if (auto leak = traceRay(w, m, nodes, p, d, probe.step_m, probe.depth_m, probe.max_range_m))
        report.leaks.push_back(std::move(*leak));
    }
  }
  return report;
}

LeakReport findSeamLeaks(const World& w, const SeamProbe& probe) { return findSeamLeaks(w, modelOf(w), probe); }

LeakReport findSeamLeaks(const World& w, const CaveModel& m, const SeamProbe& probe) {
  if (probe.targets <= 0 || probe.rays_each <= 0 || probe.min_walls < 1)
    throw WorldError("seam probe: targets and rays_each must be > 0, min_walls >= 1");
  if (!(probe.step_m > 0.0) || !(probe.max_range_m > 0.0) || !(probe.depth_m > 0.0) || !(probe.band_m > 0.0) ||
      !(probe.jitter_m >= 0.0))
    throw WorldError("seam probe: step_m, max_range_m, depth_m and band_m must be > 0, jitter_m >= 0");
  const auto nodes = nodesOf(m);
  const auto& tubes = m.tubes();
  if (static_cast<int>(tubes.size()) + 1 < probe.min_walls)
    throw WorldError("seam probe: " + std::to_string(probe.min_walls) + " walls cannot meet in a world of " +
                     std::to_string(tubes.size()) + " tube(s) and a shaft");
  std::mt19937_64 rng(probe.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto unit = [&]() {
    const double z = 2.0 * u01(rng) - 1.0, phi = 2.0 * M_PI * u01(rng);
    const double s = std::sqrt(1.0 - z * z);
    return Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z);
  };
  // Tubes by wall area (cylinder plus domes, roughly).
  std::vector<double> cum;
  double total = 0.0;
  for (const Tube& t : tubes) cum.push_back(total += (t.length_m + t.radius_a_m + t.radius_b_m) * (t.radius_a_m + t.radius_b_m));
  // A wall point of tube i and the direction into its air there.
  auto wallPoint = [&](const Tube& t, Eigen::Vector3d& inward) {
    const double s = -t.radius_a_m + (t.length_m + t.radius_a_m + t.radius_b_m) * u01(rng);
    Eigen::Vector3d c, dir;
    double r0;
    if (s < 0.0 || s > t.length_m) {
      c = s < 0.0 ? t.a_W : t.b_W;
      r0 = s < 0.0 ? t.radius_a_m : t.radius_b_m;
      dir = unit();
      if ((s < 0.0) == (dir.dot(t.axis_W) > 0.0)) dir = -dir;
    } else {
      c = t.a_W + s * t.axis_W;
      r0 = t.radiusAt(s);
      const double th = 2.0 * M_PI * u01(rng);
      dir = std::cos(th) * t.u_W + std::sin(th) * t.v_W;
    }
    inward = -dir;
    // The walls that can pass within band_m of the point (by their boxes,
    // from the smooth wall point) before the rough wall is solved for: most
    // draws meet too few and are rejected cheaply.
    const Eigen::Vector3d smooth = c + r0 * dir;
    int near = 1;
    for (const Tube& o : tubes)
      near += &o != &t && o.box_W.exteriorDistance(smooth) < probe.band_m + m.roughness().amplitude_m();
    const Shaft& sh = m.shaft();
    near += smooth.z() > sh.z_bottom_m - probe.band_m &&
            (smooth.head<2>() - sh.centre_xy).norm() < sh.radius_m + m.roughness().amplitude_m() + probe.band_m;
    if (near < probe.min_walls) return std::optional<Eigen::Vector3d>();
    return std::optional<Eigen::Vector3d>(c + m.wallRadius(c, dir, r0) * dir);
  };
  auto drawTarget = [&](Eigen::Vector3d& inward) {
    for (long attempt = 0; attempt < 20000000; ++attempt) {
      const std::size_t i = std::min(
          tubes.size() - 1,
          static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), u01(rng) * total) - cum.begin()));
      const auto wall = wallPoint(tubes[i], inward);
      if (!wall) continue;
      const Eigen::Vector3d x = *wall;
      if (m.inSky(x) || m.inBoulder(x)) continue;
      int walls = 1;
      bool inside_other = false;
      for (std::size_t j = 0; j < tubes.size() && !inside_other; ++j) {
        if (j == i) continue;
        const double f = m.tubeField(static_cast<int>(j), x);
        inside_other = f < -0.02;
        walls += std::abs(f) < probe.band_m;
      }
      const double fs = m.shaftField(x);
      if (inside_other || fs < -0.02) continue;
      walls += std::abs(fs) < probe.band_m;
      if (walls >= probe.min_walls) return x;
    }
    throw WorldError("seam probe: no seam target with " + std::to_string(probe.min_walls) + " walls within " +
                     std::to_string(probe.band_m) + " m found");
  };
  LeakReport report;
  report.label = "seams";
  for (int k = 0; k < probe.targets; ++k) {
    Eigen::Vector3d inward;
    const Eigen::Vector3d x = drawTarget(inward);
    for (int r = 0; r < probe.rays_each; ++r) {
      // A free origin 1-4 m away on the air side (up to 50 tries).
      for (int attempt = 0; attempt < 50; ++attempt) {
        Eigen::Vector3d u = unit();
        if (u.dot(inward) < 0.2) continue;
        const Eigen::Vector3d o = x + (1.0 + 3.0 * u01(rng)) * u;
        if (!m.isFree(o) || w.distanceToSurface(o, 0.5) < 0.3) continue;
        const Eigen::Vector3d d = (x + probe.jitter_m * std::cbrt(u01(rng)) * unit() - o).normalized();
        ++report.rays;
        if (auto leak = traceRay(w, m, nodes, o, d, probe.step_m, probe.depth_m, probe.max_range_m))
          report.leaks.push_back(std::move(*leak));
        break;
      }
    }
  }
  return report;
}

std::vector<LeakProbe> junctionProbes(const World& w, const LeakProbe& base) {
  const CaveModel& m = modelOf(w);
  const Eigen::Vector3d sky(m.shaft().centre_xy.x(), m.shaft().centre_xy.y(), m.shaft().z_bottom_m);
  std::vector<LeakProbe> out;
  for (const auto& [id, n] : nodesOf(m)) {
    if (n.tubes < 2 && (n.pos_W - sky).norm() > 1e-9) continue;
    LeakProbe p = base;
    p.centre_W = n.pos_W;
    p.radius_m = n.max_radius_m + 2.0;
    p.label = id;
    out.push_back(p);
  }
  return out;
}

std::string formatLeak(const Leak& l) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "exit (%.3f, %.3f, %.3f) gap %.3f m, from (%.2f, %.2f, %.2f) dir (%.4f, %.4f, %.4f), hit %.1f m, near %s:",
                l.exit_W.x(), l.exit_W.y(), l.exit_W.z(), l.gap_m, l.origin_W.x(), l.origin_W.y(), l.origin_W.z(),
                l.dir_W.x(), l.dir_W.y(), l.dir_W.z(), l.t_hit_m, l.near_node.c_str());
  std::string s = buf;
  for (const SurfaceNear& n : l.surfaces) {
    std::snprintf(buf, sizeof buf, " %s %+.3f", n.piece.c_str(), n.field_m);
    s += buf;
  }
  return s;
}

}  // namespace mcq::world
