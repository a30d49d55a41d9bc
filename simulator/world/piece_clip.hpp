#pragma once
// Internal to the mesh builder: one piece of surface (a tube, the shaft, a
// boulder) and the clipping that removes what other pieces cover.
#include <vector>

#include <Eigen/Core>

#include "world/triangle_mesh.hpp"

namespace mcq::world {

struct Piece {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
};

// What covers a piece: a set of "covers" (other tubes, the shaft, boulders,
// the rock), each a signed field < 0 where it covers the piece, and the
// piece's own implicit surface.
class Covers {
 public:
  virtual ~Covers() = default;
  // Appends the ids of the covers whose field is < 0 at p (any order).
  virtual void coveringAt(const Eigen::Vector3d& p, std::vector<int>& ids) const = 0;
  // Cover id's field at p (< 0: covered).
  virtual double field(int id, const Eigen::Vector3d& p) const = 0;
  // A point near the piece mapped onto the piece's own surface.
  virtual Eigen::Vector3d onSurface(const Eigen::Vector3d& q) const = 0;
};

// Appends the part of 'piece' that no cover covers. Each triangle is clipped
// against each cover that covers one of its vertices, one cover after another
// (Sutherland-Hodgman against each field's zero, crossings bisected on the
// piece's own surface), so where two covers meet inside a triangle (three or
// four tube walls meeting) the kept polygon has a corner there instead of a
// straight cut across it. Crossings on a triangle edge are computed from the
// whole edge, per cover, so neighbouring triangles share them bit for bit.
void appendUncovered(const Piece& piece, const Covers& covers, TriangleMesh& out);

}  // namespace mcq::world
