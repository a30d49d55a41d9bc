#include "world/piece_clip.hpp"

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

namespace mcq::world {
namespace {

using Edge = std::pair<int, int>;  // piece vertex indices, smaller first
const Edge kNoEdge{-1, -1};

// A vertex of a triangle being clipped.
struct PolyVertex {
  Eigen::Vector3d x;
  int orig{-1};        // piece vertex index, or -1 for a crossing
  Edge edge{kNoEdge};  // for a crossing: the triangle edge it lies on, if any
  int made_by{-1};     // for a crossing: the cover whose zero it is on
  bool shared{false};  // the canonical crossing of (edge, made_by): emitted once
};

// The triangle edge both vertices lie on, or kNoEdge (a cut inside the triangle).
Edge edgeOf(const PolyVertex& p, const PolyVertex& q) {
  if (p.orig >= 0 && q.orig >= 0) return std::minmax(p.orig, q.orig);
  if (p.orig >= 0) return (q.edge.first == p.orig || q.edge.second == p.orig) ? q.edge : kNoEdge;
  if (q.orig >= 0) return (p.edge.first == q.orig || p.edge.second == q.orig) ? p.edge : kNoEdge;
  return (p.edge == q.edge) ? p.edge : kNoEdge;
}

class Clipper {
 public:
  Clipper(const Piece& piece, const Covers& covers, TriangleMesh& out)
      : piece_(piece), covers_(covers), out_(out), remap_(piece.v.size(), -1) {}

  void run() {
    // The covers at each vertex (most vertices have none).
    std::vector<std::size_t> off(piece_.v.size() + 1, 0);
    std::vector<int> ids, tmp;
    for (std::size_t k = 0; k < piece_.v.size(); ++k) {
      tmp.clear();
      covers_.coveringAt(piece_.v[k], tmp);
      std::sort(tmp.begin(), tmp.end());
      tmp.erase(std::unique(tmp.begin(), tmp.end()), tmp.end());
      ids.insert(ids.end(), tmp.begin(), tmp.end());
      off[k + 1] = ids.size();
    }
    std::vector<int> active;
    for (const auto& t : piece_.t) {
      active.clear();
      for (int k = 0; k < 3; ++k) {
        const auto i = static_cast<std::size_t>(t[k]);
        active.insert(active.end(), ids.begin() + static_cast<std::ptrdiff_t>(off[i]),
                      ids.begin() + static_cast<std::ptrdiff_t>(off[i + 1]));
      }
      if (active.empty()) {
        out_.triangles.emplace_back(vertexIndex(t[0]), vertexIndex(t[1]), vertexIndex(t[2]));
        continue;
      }
      clipTriangle(t, active);
    }
  }

 private:
  bool covered(const PolyVertex& p, int id) const {
    // A crossing lies on its own cover's zero: inside for that cover.
    return p.made_by != id && covers_.field(id, p.x) < 0.0;
  }

  // Bisection between an uncovered and a covered point, on the piece's surface.
  Eigen::Vector3d bisect(Eigen::Vector3d lo, Eigen::Vector3d hi, int id) const {
    for (int it = 0; it < 20; ++it) {
      const Eigen::Vector3d mid = 0.5 * (lo + hi);
      (covers_.field(id, covers_.onSurface(mid)) < 0.0 ? hi : lo) = mid;
    }
    return covers_.onSurface(0.5 * (lo + hi));
  }

  PolyVertex crossing(const PolyVertex& in, const PolyVertex& out, int id) {
    PolyVertex c;
    c.edge = edgeOf(in, out);
    c.made_by = id;
    if (c.edge != kNoEdge) {
      // On a triangle edge: from the whole edge in its canonical order, so the
      // neighbour across it finds the same point whichever covers cut it first.
      const Eigen::Vector3d& a = piece_.v[static_cast<std::size_t>(c.edge.first)];
      const Eigen::Vector3d& b = piece_.v[static_cast<std::size_t>(c.edge.second)];
      const bool ca = covers_.field(id, a) < 0.0, cb = covers_.field(id, b) < 0.0;
      if (ca != cb) {
        const auto key = std::make_tuple(c.edge.first, c.edge.second, id);
        auto it = edge_crossing_.find(key);
        if (it == edge_crossing_.end()) it = edge_crossing_.emplace(key, ca ? bisect(b, a, id) : bisect(a, b, id)).first;
        c.x = it->second;
        c.shared = true;
        return c;
      }
    }
    c.x = bisect(in.x, out.x, id);  // a cut inside the triangle, or a cover entering and leaving one edge
    return c;
  }

  // Sutherland-Hodgman of the polygon against one cover.
  void clipAgainst(std::vector<PolyVertex>& poly, int id) {
    bool any = false;
    for (const auto& p : poly) any = any || covered(p, id);
    if (!any) return;
    std::vector<PolyVertex> next;
    const std::size_t n = poly.size();
    for (std::size_t k = 0; k < n; ++k) {
      const PolyVertex& p = poly[k];
      const PolyVertex& q = poly[(k + 1) % n];
      const bool cp = covered(p, id), cq = covered(q, id);
      if (!cp) next.push_back(p);
      if (cp != cq) next.push_back(cp ? crossing(q, p, id) : crossing(p, q, id));
    }
    poly = std::move(next);
  }

  void clipTriangle(const Eigen::Vector3i& t, std::vector<int>& active) {
    std::sort(active.begin(), active.end());
    active.erase(std::unique(active.begin(), active.end()), active.end());
    std::vector<PolyVertex> poly;
    std::vector<int> found;
    // Covers in a fixed order; a cut may reach a cover none of the triangle's
    // vertices is in (the corner where a third wall meets): then again with it.
    for (int round = 0; round < 4; ++round) {
      poly.clear();
      for (int k = 0; k < 3; ++k) {
        PolyVertex p;
        p.x = piece_.v[static_cast<std::size_t>(t[k])];
        p.orig = t[k];
        poly.push_back(p);
      }
      for (const int id : active) {
        clipAgainst(poly, id);
        if (poly.size() < 3) return;  // all covered
      }
      bool grew = false;
      for (const auto& p : poly) {
        if (p.orig >= 0) continue;
        found.clear();
        covers_.coveringAt(p.x, found);
        for (const int id : found) {
          if (id == p.made_by || std::binary_search(active.begin(), active.end(), id)) continue;
          active.insert(std::upper_bound(active.begin(), active.end(), id), id);
          grew = true;
        }
      }
      if (!grew) break;
    }
    std::vector<int> idx;
    for (const auto& p : poly) idx.push_back(emit(p));
    for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
      if (idx[0] == idx[k] || idx[k] == idx[k + 1] || idx[0] == idx[k + 1]) continue;
      out_.triangles.emplace_back(idx[0], idx[k], idx[k + 1]);
    }
  }

  int vertexIndex(int i) {
    int& r = remap_[static_cast<std::size_t>(i)];
    if (r < 0) {
      r = static_cast<int>(out_.vertices.size());
      out_.vertices.push_back(piece_.v[static_cast<std::size_t>(i)].cast<float>());
    }
    return r;
  }

  int emit(const PolyVertex& p) {
    if (p.orig >= 0) return vertexIndex(p.orig);
    if (p.shared) {
      const auto key = std::make_tuple(p.edge.first, p.edge.second, p.made_by);
      const auto it = emitted_.find(key);
      if (it != emitted_.end()) return it->second;
      const int i = static_cast<int>(out_.vertices.size());
      out_.vertices.push_back(p.x.cast<float>());
      emitted_.emplace(key, i);
      return i;
    }
    out_.vertices.push_back(p.x.cast<float>());
    return static_cast<int>(out_.vertices.size()) - 1;
  }

  const Piece& piece_;
  const Covers& covers_;
  TriangleMesh& out_;
  std::vector<int> remap_;
  std::map<std::tuple<int, int, int>, Eigen::Vector3d> edge_crossing_;
  std::map<std::tuple<int, int, int>, int> emitted_;
};

}  // namespace

void appendUncovered(const Piece& piece, const Covers& covers, TriangleMesh& out) {
  Clipper(piece, covers, out).run();
}

}  // namespace mcq::world
