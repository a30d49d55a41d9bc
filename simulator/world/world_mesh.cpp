#include "world/world_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "world/piece_clip.hpp"

namespace mcq::world {
namespace {

// A vertex counts as inside another piece's air only if it is clearly inside
// (by kInsideEps): where two pieces share a surface (two domes of equal radius
// at a junction) both copies are kept rather than both dropped.
constexpr double kInsideEps = 1e-3;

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


// How far a piece's triangles stray from its own implicit surface, in its
// field's units, at their centroids and edge midpoints (the chords' sag,
// ~e^2 / 8r: a few mm for 0.35 m edges on a 3 m tube): inward (into the air,
// where the wall is convex) and outward (into the rock, where roughness makes it
// concave).
struct SheetSag {
  double inward_m{0.0};
  double outward_m{0.0};
};
template <typename Field>
SheetSag sheetSag(const Piece& p, const Field& field) {
  SheetSag s;
  for (const auto& t : p.t) {
    const Eigen::Vector3d& a = p.v[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = p.v[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = p.v[static_cast<std::size_t>(t[2])];
    for (const Eigen::Vector3d& q : {Eigen::Vector3d((a + b + c) / 3.0), Eigen::Vector3d(0.5 * (a + b)),
                                     Eigen::Vector3d(0.5 * (b + c)), Eigen::Vector3d(0.5 * (c + a))}) {
      const double f = field(q);
      s.inward_m = std::max(s.inward_m, -f);
      s.outward_m = std::max(s.outward_m, f);
    }
  }
  return s;
}

// The icosphere's faces lie up to (1 - inscribed) * radius inside its sphere
// (1.8 % at two subdivisions: 2 cm on a 1.2 m boulder).
double icosphereInscribed(int subdivisions) {
  const Piece unit = icosphere(subdivisions);
  double inscribed = 1.0;
  for (const auto& t : unit.t) {
    const Eigen::Vector3d& a = unit.v[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (unit.v[static_cast<std::size_t>(t[1])] - a)
                                  .cross(unit.v[static_cast<std::size_t>(t[2])] - a)
                                  .normalized();
    inscribed = std::min(inscribed, std::abs(n.dot(a)));
  }
  return inscribed;
}

// What covers what. A piece is covered by another only where it is surely
// behind the other's triangles: deeper in a tube's (or the shaft's) air than
// that piece's sheet ever sags inward, plus kInsideEps; inside the sphere
// inscribed in a boulder's faces. The two pieces' sheets then cross along
// their seam. Covering at the analytic surfaces left slits: a wall clipped at
// a boulder's true sphere left one between its cut and the boulder's faces;
// a tube clipped 1 mm inside another's air ended short of the
// other's sagging chords (2-8 mm gaps at two-branch's j1 and its shaft).
struct CoverContext {
  const CaveModel& m;
  std::vector<double> tube_depth;  // inward sheet sag of each tube
  double shaft_depth{0.0};
  double wall_outward{0.0};        // outward sag of any tube or the shaft
  double inscribed{1.0};

  int nTubes() const { return static_cast<int>(m.tubes().size()); }
  double tubeCover(int j, const Eigen::Vector3d& p) const {
    return m.tubeField(j, p) + tube_depth[static_cast<std::size_t>(j)] + kInsideEps;
  }
  double shaftCover(const Eigen::Vector3d& p) const { return m.shaftField(p) + shaft_depth + kInsideEps; }
  double boulderCover(int k, const Eigen::Vector3d& p) const {
    const Boulder& b = m.boulders()[static_cast<std::size_t>(k)];
    return (p - b.centre_W).norm() - inscribed * b.radius_m + kInsideEps;
  }
  // Boulders other than 'except' covering p, as ids base + k.
  void bouldersAt(const Eigen::Vector3d& p, int except, int base, std::vector<int>& ids) const {
    const auto& bs = m.boulders();
    for (int k = 0; k < static_cast<int>(bs.size()); ++k) {
      if (k == except) continue;
      const double reach = bs[static_cast<std::size_t>(k)].radius_m;
      if ((p - bs[static_cast<std::size_t>(k)].centre_W).squaredNorm() > reach * reach) continue;
      if (boulderCover(k, p) < 0.0) ids.push_back(base + k);
    }
  }
  // Rock for a boulder: outside every tube and the shaft by more than their
  // sheets sag outward (a boulder's cut then lies beyond the wall's triangles).
  double rockCover(const Eigen::Vector3d& p) const {
    double g = m.shaftField(p);
    for (int j = 0; j < nTubes(); ++j) {
      if (!m.tubes()[static_cast<std::size_t>(j)].box_W.contains(p)) continue;
      g = std::min(g, m.tubeField(j, p));
    }
    return wall_outward + kInsideEps - g;
  }
};

// Covers of a wall (a tube or the shaft): ids 0..n-1 the tubes, n the shaft,
// n + 1 + k boulder k.
class WallCovers : public Covers {
 public:
  WallCovers(const CoverContext& ctx, int self_tube) : ctx_(ctx), self_(self_tube) {}
  void coveringAt(const Eigen::Vector3d& p, std::vector<int>& ids) const override {
    const int n = ctx_.nTubes();
    for (int j = 0; j < n; ++j) {
      if (j == self_ || !ctx_.m.tubes()[static_cast<std::size_t>(j)].box_W.contains(p)) continue;
      if (ctx_.tubeCover(j, p) < 0.0) ids.push_back(j);
    }
    if (self_ >= 0 && ctx_.shaftCover(p) < 0.0) ids.push_back(n);
    ctx_.bouldersAt(p, -1, n + 1, ids);
  }
  double field(int id, const Eigen::Vector3d& p) const override {
    const int n = ctx_.nTubes();
    if (id < n) return ctx_.tubeCover(id, p);
    if (id == n) return ctx_.shaftCover(p);
    return ctx_.boulderCover(id - n - 1, p);
  }

 protected:
  const CoverContext& ctx_;
  int self_;
};

class TubeCovers : public WallCovers {
 public:
  TubeCovers(const CoverContext& ctx, int tube) : WallCovers(ctx, tube) {}
  // Onto the wall along the ray from the nearest axis point: how tubePiece
  // places its vertices, and the zero of CaveModel::tubeField.
  Eigen::Vector3d onSurface(const Eigen::Vector3d& q) const override {
    const Tube& t = ctx_.m.tubes()[static_cast<std::size_t>(self_)];
    const double s = std::clamp((q - t.a_W).dot(t.axis_W), 0.0, t.length_m);
    const Eigen::Vector3d c = t.a_W + s * t.axis_W;
    const Eigen::Vector3d r = q - c;
    const double n = r.norm();
    if (n < 1e-9) return q;
    const Eigen::Vector3d dir = r / n;
    return c + ctx_.m.wallRadius(c, dir, t.radiusAt(s)) * dir;
  }
};

class ShaftCovers : public WallCovers {
 public:
  explicit ShaftCovers(const CoverContext& ctx) : WallCovers(ctx, -1) {}
  Eigen::Vector3d onSurface(const Eigen::Vector3d& q) const override {
    const Shaft& s = ctx_.m.shaft();
    const Eigen::Vector3d c(s.centre_xy.x(), s.centre_xy.y(), q.z());
    Eigen::Vector3d dir(q.x() - c.x(), q.y() - c.y(), 0.0);
    const double n = dir.norm();
    if (n < 1e-9) return q;
    dir /= n;
    return c + ctx_.m.wallRadius(c, dir, s.radius_m) * dir;
  }
};

// Covers of boulder b: id 0 the rock (buried), 1 + k another boulder k.
class BoulderCovers : public Covers {
 public:
  BoulderCovers(const CoverContext& ctx, int b) : ctx_(ctx), b_(b) {}
  void coveringAt(const Eigen::Vector3d& p, std::vector<int>& ids) const override {
    if (ctx_.rockCover(p) < 0.0) ids.push_back(0);
    ctx_.bouldersAt(p, b_, 1, ids);
  }
  double field(int id, const Eigen::Vector3d& p) const override {
    return id == 0 ? ctx_.rockCover(p) : ctx_.boulderCover(id - 1, p);
  }
  Eigen::Vector3d onSurface(const Eigen::Vector3d& q) const override {
    const Boulder& bd = ctx_.m.boulders()[static_cast<std::size_t>(b_)];
    const Eigen::Vector3d r = q - bd.centre_W;
    const double n = r.norm();
    return n < 1e-9 ? q : Eigen::Vector3d(bd.centre_W + bd.radius_m / n * r);
  }

 private:
  const CoverContext& ctx_;
  int b_;
};

}  // namespace

TriangleMesh buildWorldMesh(const WorldSpec& spec, const MeshConfig& config) {
  return buildWorldMesh(CaveModel(spec, config.cave), config);
}

TriangleMesh buildWorldMesh(const CaveModel& m, const MeshConfig& config) {
  if (!(config.edge_length_m > 0.0)) throw WorldError("MeshConfig.edge_length_m must be > 0");
  const auto& tubes = m.tubes();
  CoverContext ctx{m, {}, 0.0, 0.0, 1.0};
  ctx.inscribed = icosphereInscribed(config.boulder_subdivisions);
  std::vector<Piece> tube_pieces;
  for (int i = 0; i < ctx.nTubes(); ++i) {
    tube_pieces.push_back(tubePiece(m, tubes[static_cast<std::size_t>(i)], config.edge_length_m));
    const SheetSag s = sheetSag(tube_pieces.back(), [&](const Eigen::Vector3d& q) { return m.tubeField(i, q); });
    ctx.tube_depth.push_back(s.inward_m);
    ctx.wall_outward = std::max(ctx.wall_outward, s.outward_m);
  }
  const Piece shaft = shaftPiece(m, config.edge_length_m);
  const SheetSag ss = sheetSag(shaft, [&](const Eigen::Vector3d& q) { return m.shaftField(q); });
  ctx.shaft_depth = ss.inward_m;
  ctx.wall_outward = std::max(ctx.wall_outward, ss.outward_m);

  TriangleMesh out;
  for (int i = 0; i < ctx.nTubes(); ++i)
    appendUncovered(tube_pieces[static_cast<std::size_t>(i)], TubeCovers(ctx, i), out);
  appendUncovered(shaft, ShaftCovers(ctx), out);
  const Piece unit = icosphere(config.boulder_subdivisions);
  for (int b = 0; b < static_cast<int>(m.boulders().size()); ++b) {
    const Boulder& bd = m.boulders()[static_cast<std::size_t>(b)];
    Piece p = unit;
    for (auto& v : p.v) v = bd.centre_W + bd.radius_m * v;
    appendUncovered(p, BoulderCovers(ctx, b), out);
  }
  return out;
}

}  // namespace mcq::world
