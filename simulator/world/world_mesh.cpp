#include "world/world_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace mcq::world {
namespace {

// A vertex counts as inside another piece's air only if it is clearly inside
// (by kInsideEps): where two pieces share a surface (two domes of equal radius
// at a junction) both copies are kept rather than both dropped.
constexpr double kInsideEps = 1e-3;

// One piece of surface (a tube, the shaft, a boulder) before clipping.
struct Piece {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
};

// Rows of ring vertices joined by quads; rows may start/end with a pole
// vertex (a row of size 1) that is joined by a fan.
void stitchRows(const std::vector<int>& row_start, const std::vector<int>& row_size, int n_theta,
                std::vector<Eigen::Vector3i>& tris) {
  for (std::size_t r = 0; r + 1 < row_start.size(); ++r) {
    const int a0 = row_start[r], b0 = row_start[r + 1];
    if (row_size[r] == 1) {
      for (int k = 0; k < n_theta; ++k) tris.emplace_back(a0, b0 + k, b0 + (k + 1) % n_theta);
    } else if (row_size[r + 1] == 1) {
      for (int k = 0; k < n_theta; ++k) tris.emplace_back(a0 + k, b0, a0 + (k + 1) % n_theta);
    } else {
      for (int k = 0; k < n_theta; ++k) {
        const int k1 = (k + 1) % n_theta;
        tris.emplace_back(a0 + k, b0 + k, b0 + k1);
        tris.emplace_back(a0 + k, b0 + k1, a0 + k1);
      }
    }
  }
}

Piece tubePiece(const CaveModel& m, const Tube& t, double edge_m) {
  Piece p;
  const int n_theta = std::max(16, static_cast<int>(std::ceil(2.0 * M_PI * t.maxRadius() / edge_m)));
  const int n_s = std::max(2, static_cast<int>(std::ceil(t.length_m / edge_m)));
  const int n_cap_a = std::max(3, static_cast<int>(std::ceil(0.5 * M_PI * t.radius_a_m / edge_m)));
  const int n_cap_b = std::max(3, static_cast<int>(std::ceil(0.5 * M_PI * t.radius_b_m / edge_m)));
  std::vector<int> row_start, row_size;
  // A ring: centre c, direction = ca * axis + sa * (cos th u + sin th v).
  auto ring = [&](const Eigen::Vector3d& c, double ca, double sa, double r0) {
    row_start.push_back(static_cast<int>(p.v.size()));
    row_size.push_back(n_theta);
    for (int k = 0; k < n_theta; ++k) {
      const double th = 2.0 * M_PI * k / n_theta;
      const Eigen::Vector3d dir = ca * t.axis_W + sa * (std::cos(th) * t.u_W + std::sin(th) * t.v_W);
      p.v.push_back(c + m.wallRadius(c, dir, r0) * dir);
    }
  };
  auto pole = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& dir, double r0) {
    row_start.push_back(static_cast<int>(p.v.size()));
    row_size.push_back(1);
    p.v.push_back(c + m.wallRadius(c, dir, r0) * dir);
  };
  // Dome at a (pointing -axis), the cylinder, dome at b (pointing +axis).
  pole(t.a_W, -t.axis_W, t.radius_a_m);
  for (int j = 1; j < n_cap_a; ++j) {
    const double phi = 0.5 * M_PI * j / n_cap_a;  // from the pole
    ring(t.a_W, -std::cos(phi), std::sin(phi), t.radius_a_m);
  }
  for (int i = 0; i <= n_s; ++i) {
    const double s = t.length_m * i / n_s;
    ring(t.a_W + s * t.axis_W, 0.0, 1.0, t.radiusAt(s));
  }
  for (int j = n_cap_b - 1; j >= 1; --j) {
    const double phi = 0.5 * M_PI * j / n_cap_b;
    ring(t.b_W, std::cos(phi), std::sin(phi), t.radius_b_m);
  }
  pole(t.b_W, t.axis_W, t.radius_b_m);
  stitchRows(row_start, row_size, n_theta, p.t);
  return p;
}

Piece shaftPiece(const CaveModel& m, double edge_m) {
  Piece p;
  const Shaft& s = m.shaft();
  const int n_theta = std::max(16, static_cast<int>(std::ceil(2.0 * M_PI * s.radius_m / edge_m)));
  const double h = s.z_top_m - s.z_bottom_m;
  const int n_z = std::max(2, static_cast<int>(std::ceil(h / edge_m)));
  std::vector<int> row_start, row_size;
  for (int i = 0; i <= n_z; ++i) {
    const Eigen::Vector3d c(s.centre_xy.x(), s.centre_xy.y(), s.z_bottom_m + h * i / n_z);
    row_start.push_back(static_cast<int>(p.v.size()));
    row_size.push_back(n_theta);
    for (int k = 0; k < n_theta; ++k) {
      const double th = 2.0 * M_PI * k / n_theta;
      const Eigen::Vector3d dir(std::cos(th), std::sin(th), 0.0);
      // Keep the rim exactly at z_top so the opening is a clean cut.
      p.v.push_back(c + m.wallRadius(c, dir, s.radius_m) * dir);
    }
  }
  stitchRows(row_start, row_size, n_theta, p.t);
  return p;
}

Piece icosphere(int subdivisions) {
  Piece p;
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const double raw[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                             {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (const auto& r : raw) p.v.push_back(Eigen::Vector3d(r[0], r[1], r[2]).normalized());
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (const auto& f : faces) p.t.emplace_back(f[0], f[1], f[2]);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.v.push_back((p.v[static_cast<std::size_t>(a)] + p.v[static_cast<std::size_t>(b)]).normalized());
      const int idx = static_cast<int>(p.v.size()) - 1;
      mid.emplace(key, idx);
      return idx;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& t : p.t) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.emplace_back(t[0], ab, ca);
      next.emplace_back(t[1], bc, ab);
      next.emplace_back(t[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    p.t = std::move(next);
  }
  return p;
}

// Appends the part of 'piece' that is not covered. coveredField(p) < 0 means
// p is covered (inside another piece's air, or in the rock for a boulder).
// Triangles with all vertices covered are dropped, with none kept, and the
// straddling ones are clipped at the field's zero (bisection along their
// edges), so the pieces meet along their intersection curve without gaps or
// protruding fragments. The crossing on an edge is computed from its endpoints
// in a canonical order, so neighbouring triangles share it bit for bit.
//
// The bisection runs on the piece's own surface, not on the chord: onSurface
// maps a point of the edge to the piece's implicit wall. On the chord a point
// lies inside the wall by the sag (e^2 / 8r, ~2 mm for 0.35 m edges on an
// 8 m dome), more than kInsideEps; where two tubes share a dome at a junction
// each copy's chord then counted as inside the other's air, both copies
// were clipped back from the seam with a third tube, and rays leaked through
// the strip between (lava-tube world, session 5: at j2 and s1, free space
// mapped inside the rock and the planner's searches capped on frontiers there).
template <typename Field, typename OnSurface>
void appendUncovered(const Piece& piece, const Field& coveredField, const OnSurface& onSurface, TriangleMesh& out) {
  std::vector<double> f(piece.v.size());
  for (std::size_t k = 0; k < piece.v.size(); ++k) f[k] = coveredField(piece.v[k]);
  std::vector<int> remap(piece.v.size(), -1);
  auto vertexIndex = [&](int i) {
    int& r = remap[static_cast<std::size_t>(i)];
    if (r < 0) {
      r = static_cast<int>(out.vertices.size());
      out.vertices.push_back(piece.v[static_cast<std::size_t>(i)].cast<float>());
    }
    return r;
  };
  std::map<std::pair<int, int>, int> crossing_index;  // edge -> output vertex
  auto crossing = [&](int i, int j) {
    const auto key = std::minmax(i, j);
    const auto it = crossing_index.find(key);
    if (it != crossing_index.end()) return it->second;
    // key.first/second in canonical order; bisection keeps 'lo' uncovered.
    Eigen::Vector3d lo = piece.v[static_cast<std::size_t>(key.first)];
    Eigen::Vector3d hi = piece.v[static_cast<std::size_t>(key.second)];
    if (f[static_cast<std::size_t>(key.first)] < 0.0) std::swap(lo, hi);
    for (int it2 = 0; it2 < 20; ++it2) {
      const Eigen::Vector3d mid = 0.5 * (lo + hi);
      (coveredField(onSurface(mid)) < 0.0 ? hi : lo) = mid;
    }
    const int idx = static_cast<int>(out.vertices.size());
    const Eigen::Vector3d x = onSurface(Eigen::Vector3d(0.5 * (lo + hi)));
    out.vertices.push_back(x.cast<float>());
    crossing_index.emplace(key, idx);
    return idx;
  };
  for (const auto& t : piece.t) {
    const bool c[3] = {f[static_cast<std::size_t>(t[0])] < 0.0, f[static_cast<std::size_t>(t[1])] < 0.0,
                       f[static_cast<std::size_t>(t[2])] < 0.0};
    if (c[0] && c[1] && c[2]) continue;
    if (!c[0] && !c[1] && !c[2]) {
      out.triangles.emplace_back(vertexIndex(t[0]), vertexIndex(t[1]), vertexIndex(t[2]));
      continue;
    }
    // Sutherland-Hodgman against the implicit surface: 3 or 4 vertices.
    int poly[4];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3;
      if (!c[k]) poly[n++] = vertexIndex(t[k]);
      if (c[k] != c[k1]) poly[n++] = crossing(t[k], t[k1]);
    }
    for (int k = 1; k + 1 < n; ++k) out.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
  }
}

}  // namespace

TriangleMesh buildWorldMesh(const WorldSpec& spec, const MeshConfig& config) {
  return buildWorldMesh(CaveModel(spec, config.cave), config);
}

TriangleMesh buildWorldMesh(const CaveModel& m, const MeshConfig& config) {
  if (!(config.edge_length_m > 0.0)) throw WorldError("MeshConfig.edge_length_m must be > 0");
  TriangleMesh out;
  const auto& tubes = m.tubes();
  const int n_tubes = static_cast<int>(tubes.size());
  // Signed "covering" fields, < 0 when covered (kInsideEps inside the other
  // piece, so shared surfaces are kept by both pieces).
  // A boulder is meshed as an icosphere inside its sphere: its faces lie up
  // to (1 - inscribed) * radius inside it (1.8 % at two subdivisions: 2 cm
  // on a 1.2 m boulder). Walls are covered only inside the faces' inscribed sphere,
  // or the wall clipped at the true sphere left a sliver open between its cut
  // and the boulder's faces for rays to leak through into the rock.
  const Piece unit = icosphere(config.boulder_subdivisions);
  double inscribed = 1.0;
  for (const auto& t : unit.t) {
    const Eigen::Vector3d& a = unit.v[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (unit.v[static_cast<std::size_t>(t[1])] - a)
                                  .cross(unit.v[static_cast<std::size_t>(t[2])] - a)
                                  .normalized();
    inscribed = std::min(inscribed, std::abs(n.dot(a)));
  }
  auto boulderField = [&](const Eigen::Vector3d& p, int except) {
    double g = 1e300;
    const auto& bs = m.boulders();
    for (int k = 0; k < static_cast<int>(bs.size()); ++k) {
      if (k == except) continue;
      const Boulder& b = bs[static_cast<std::size_t>(k)];
      const double d_sq = (p - b.centre_W).squaredNorm();
      const double reach = b.radius_m + 1.0;
      if (d_sq > reach * reach) continue;  // far: the sign is all that matters
      g = std::min(g, std::sqrt(d_sq) - inscribed * b.radius_m + kInsideEps);
    }
    return g;
  };
  auto airField = [&](const Eigen::Vector3d& p, int except_tube, bool with_shaft) {
    double g = with_shaft ? m.shaftField(p) : 1e300;
    for (int j = 0; j < n_tubes; ++j) {
      if (j == except_tube || !tubes[static_cast<std::size_t>(j)].box_W.contains(p)) continue;
      g = std::min(g, m.tubeField(j, p));
    }
    return g;
  };
  for (int i = 0; i < n_tubes; ++i) {
    const Tube& tube = tubes[static_cast<std::size_t>(i)];
    const Piece p = tubePiece(m, tube, config.edge_length_m);
    // A point onto the tube's wall, along the ray from its nearest axis point
    // (the same construction tubePiece places vertices with, and the zero of
    // CaveModel::tubeField).
    const auto onWall = [&](const Eigen::Vector3d& q) {
      const double s = std::clamp((q - tube.a_W).dot(tube.axis_W), 0.0, tube.length_m);
      const Eigen::Vector3d c = tube.a_W + s * tube.axis_W;
      const Eigen::Vector3d r = q - c;
      const double n = r.norm();
      if (n < 1e-9) return q;
      const Eigen::Vector3d dir = r / n;
      return Eigen::Vector3d(c + m.wallRadius(c, dir, tube.radiusAt(s)) * dir);
    };
    appendUncovered(
        p, [&](const Eigen::Vector3d& q) { return std::min(airField(q, i, true) + kInsideEps, boulderField(q, -1)); },
        onWall, out);
  }
  const Shaft& shaft = m.shaft();
  const auto onShaftWall = [&](const Eigen::Vector3d& q) {
    const Eigen::Vector3d c(shaft.centre_xy.x(), shaft.centre_xy.y(), q.z());
    Eigen::Vector3d dir(q.x() - c.x(), q.y() - c.y(), 0.0);
    const double n = dir.norm();
    if (n < 1e-9) return q;
    dir /= n;
    return Eigen::Vector3d(c + m.wallRadius(c, dir, shaft.radius_m) * dir);
  };
  appendUncovered(
      shaftPiece(m, config.edge_length_m),
      [&](const Eigen::Vector3d& q) { return std::min(airField(q, -1, false) + kInsideEps, boulderField(q, -1)); },
      onShaftWall, out);
  for (int b = 0; b < static_cast<int>(m.boulders().size()); ++b) {
    const Boulder& bd = m.boulders()[static_cast<std::size_t>(b)];
    Piece p = unit;
    for (auto& v : p.v) v = bd.centre_W + bd.radius_m * v;
    // Covered when buried in the rock (outside all air) or inside another
    // boulder; the crossings on the boulder's sphere (see appendUncovered).
    const auto onSphere = [&](const Eigen::Vector3d& q) {
      const Eigen::Vector3d r = q - bd.centre_W;
      const double n = r.norm();
      return n < 1e-9 ? q : Eigen::Vector3d(bd.centre_W + bd.radius_m / n * r);
    };
    appendUncovered(
        p, [&](const Eigen::Vector3d& q) { return std::min(kInsideEps - airField(q, -1, true), boulderField(q, b)); },
        onSphere, out);
  }
  return out;
}

}  // namespace mcq::world
