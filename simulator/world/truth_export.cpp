#include "world/truth_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <octomap/OcTree.h>

#include "world/embree_scene.hpp"

namespace mcq::world {
namespace {

// OctoMap's key of a coordinate at full depth (OcTreeKey convention).
constexpr int kKeyOffset = 32768;

class VoxelGrid {
 public:
  VoxelGrid(const Eigen::AlignedBox3d& box, double res, int pad) : res_(res) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = static_cast<int>(std::floor(box.min()[a] / res)) - pad;
      const int hi = static_cast<int>(std::floor(box.max()[a] / res)) + pad;
      n_[a] = hi - lo_[a] + 1;
    }
    const std::size_t cells = static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(n_[2]);
    free_.assign((cells + 63) / 64, 0);
    occ_.assign((cells + 63) / 64, 0);
  }
  int n(int a) const { return n_[a]; }
  int lo(int a) const { return lo_[a]; }
  std::size_t index(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(n_[0]) + static_cast<std::size_t>(ix);
  }
  // Centre of a voxel: OctoMap's keyToCoord at full depth.
  double centre(int a, int i) const { return (static_cast<double>(lo_[a] + i) + 0.5) * res_; }
  // Index range [i0, i1] of voxels whose centres can lie in [x0, x1] on axis a.
  void range(int a, double x0, double x1, int& i0, int& i1) const {
    i0 = std::max(0, static_cast<int>(std::floor(x0 / res_)) - lo_[a]);
    i1 = std::min(n_[a] - 1, static_cast<int>(std::floor(x1 / res_)) - lo_[a]);
  }
  static bool get(const std::vector<std::uint64_t>& b, std::size_t i) { return (b[i >> 6] >> (i & 63)) & 1u; }
  static void set(std::vector<std::uint64_t>& b, std::size_t i) { b[i >> 6] |= std::uint64_t{1} << (i & 63); }

  std::vector<std::uint64_t> free_, occ_;

 private:
  double res_;
  int lo_[3]{}, n_[3]{};
};

void classifyCave(const CaveModel& m, VoxelGrid& g) {
  // Tube by tube over each tube's box: only voxels near a tube are evaluated.
  const int n_tubes = static_cast<int>(m.tubes().size());
  for (int piece = 0; piece <= n_tubes; ++piece) {
    const bool shaft = piece == n_tubes;
    Eigen::AlignedBox3d box;
    if (shaft) {
      const Shaft& s = m.shaft();
      const double r = s.radius_m + m.roughness().amplitude_m();
      box = Eigen::AlignedBox3d(Eigen::Vector3d(s.centre_xy.x() - r, s.centre_xy.y() - r, s.z_bottom_m),
                                Eigen::Vector3d(s.centre_xy.x() + r, s.centre_xy.y() + r, s.z_top_m));
    } else {
      box = m.tubes()[static_cast<std::size_t>(piece)].box_W;
    }
    std::vector<Boulder> near;
    for (const Boulder& b : m.boulders()) {
      const Eigen::Vector3d r = Eigen::Vector3d::Constant(b.radius_m);
      if (box.intersects(Eigen::AlignedBox3d(b.centre_W - r, b.centre_W + r))) near.push_back(b);
    }
    int i0[3], i1[3];
    for (int a = 0; a < 3; ++a) g.range(a, box.min()[a], box.max()[a], i0[a], i1[a]);
    for (int iz = i0[2]; iz <= i1[2]; ++iz)
      for (int iy = i0[1]; iy <= i1[1]; ++iy)
        for (int ix = i0[0]; ix <= i1[0]; ++ix) {
          const std::size_t id = g.index(ix, iy, iz);
          if (VoxelGrid::get(g.free_, id)) continue;
          const Eigen::Vector3d p(g.centre(0, ix), g.centre(1, iy), g.centre(2, iz));
          const bool in = shaft ? m.inShaft(p) : m.inTube(piece, p);
          if (!in) continue;
          bool rock = false;
          for (const Boulder& b : near) rock = rock || (p - b.centre_W).squaredNorm() < b.radius_m * b.radius_m;
          if (!rock) VoxelGrid::set(g.free_, id);
        }
  }
}

void classifyMesh(const World& w, VoxelGrid& g) {
  // One ray per voxel row along +x; a voxel is free when an odd number of
  // surface crossings lie before its centre (ray parity).
  EmbreeScene scene(w.mesh());
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> hits;
  const double x0 = g.centre(0, 0) - 1.0;
  for (int iz = 0; iz < g.n(2); ++iz)
    for (int iy = 0; iy < g.n(1); ++iy) {
      const Eigen::Vector3f org(static_cast<float>(x0), static_cast<float>(g.centre(1, iy)),
                                static_cast<float>(g.centre(2, iz)));
      hits.clear();
      float t = 0.0f;
      while (const auto h = scene.firstHit(org, Eigen::Vector3f::UnitX(), t, inf)) {
        hits.push_back(*h);
        t = *h + std::max(1e-4f, 1e-6f * *h);
        if (hits.size() > 100000) break;
      }
      if (hits.size() < 2) continue;
      std::size_t k = 0;
      for (int ix = 0; ix < g.n(0); ++ix) {
        const double tc = g.centre(0, ix) - x0;
        while (k < hits.size() && hits[k] < tc) ++k;
        if (k % 2 == 1 && k < hits.size()) VoxelGrid::set(g.free_, g.index(ix, iy, iz));
      }
    }
}

TruthStats classify(const World& world, double res, VoxelGrid& g) {
  const CaveModel* m = world.caveModel();
  if (m) classifyCave(*m, g);
  else classifyMesh(world, g);
  // The wall shell: non-free face neighbours of free voxels, not in the sky.
  TruthStats s;
  s.resolution_m = res;
  const int nx = g.n(0), ny = g.n(1), nz = g.n(2);
  const double z_sky = m ? m->shaft().z_top_m : std::numeric_limits<double>::infinity();
  for (int iz = 1; iz < nz - 1; ++iz)
    for (int iy = 1; iy < ny - 1; ++iy)
      for (int ix = 1; ix < nx - 1; ++ix) {
        const std::size_t id = g.index(ix, iy, iz);
        if (!VoxelGrid::get(g.free_, id)) continue;
        ++s.free_voxels;
        const int nb[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& d : nb) {
          const std::size_t j = g.index(ix + d[0], iy + d[1], iz + d[2]);
          if (VoxelGrid::get(g.free_, j) || VoxelGrid::get(g.occ_, j)) continue;
          if (g.centre(2, iz + d[2]) >= z_sky) continue;
          VoxelGrid::set(g.occ_, j);
          ++s.occupied_voxels;
        }
      }
  const double v = res * res * res;
  s.free_volume_m3 = static_cast<double>(s.free_voxels) * v;
  s.occupied_volume_m3 = static_cast<double>(s.occupied_voxels) * v;
  return s;
}

void checkResolution(const World& world, double res) {
  if (!(res > 0.0) || !std::isfinite(res)) throw WorldError("truth export: resolution_m must be > 0");
  const Eigen::Vector3d ext = world.bounds().sizes() / res;
  if (ext.maxCoeff() > 30000.0) throw WorldError("truth export: resolution_m too fine for the world's bounds");
  const Eigen::Vector3d far = world.bounds().min().cwiseAbs().cwiseMax(world.bounds().max().cwiseAbs());
  if (far.maxCoeff() / res > 32000.0) throw WorldError("truth export: world too far from the origin for OctoMap keys at this resolution_m");
  const double cells = (ext.x() + 6) * (ext.y() + 6) * (ext.z() + 6);
  if (cells > 8e9) throw WorldError("truth export: resolution_m too fine (grid over 8e9 voxels)");
}

}  // namespace

TruthStats computeTruth(const World& world, double resolution_m) {
  checkResolution(world, resolution_m);
  VoxelGrid g(world.bounds(), resolution_m, 2);
  return classify(world, resolution_m, g);
}

TruthStats exportTruth(const World& world, double resolution_m, const std::string& out_bt) {
  checkResolution(world, resolution_m);
  VoxelGrid g(world.bounds(), resolution_m, 2);
  const TruthStats s = classify(world, resolution_m, g);
  octomap::OcTree tree(resolution_m);
  const float l_free = tree.getClampingThresMinLog();
  const float l_occ = tree.getClampingThresMaxLog();
  for (int iz = 0; iz < g.n(2); ++iz)
    for (int iy = 0; iy < g.n(1); ++iy)
      for (int ix = 0; ix < g.n(0); ++ix) {
        const std::size_t id = g.index(ix, iy, iz);
        const bool f = VoxelGrid::get(g.free_, id), o = VoxelGrid::get(g.occ_, id);
        if (!f && !o) continue;
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(g.lo(0) + ix + kKeyOffset),
                                     static_cast<octomap::key_type>(g.lo(1) + iy + kKeyOffset),
                                     static_cast<octomap::key_type>(g.lo(2) + iz + kKeyOffset));
        tree.setNodeValue(key, f ? l_free : l_occ, /*lazy_eval=*/true);
      }
  tree.updateInnerOccupancy();
  tree.prune();
  if (!tree.writeBinary(out_bt)) throw WorldError(out_bt + ": cannot write OctoMap file");
  return s;
}

}  // namespace mcq::world
