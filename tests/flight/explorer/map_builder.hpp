#pragma once
// Hand-built maps for the explorer tests: boxes of free / occupied cells given as
// integer cell indices (cell i spans [i*0.2, (i+1)*0.2) m at 0.2 m resolution).
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTreeKey.h>

namespace mcq::explorer::testing {

struct CellBox {
  int x0, x1, y0, y1, z0, z1;  // inclusive index ranges
};

inline octomap::OcTreeKey cellKey(int ix, int iy, int iz) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(32768 + ix),
                            static_cast<octomap::key_type>(32768 + iy),
                            static_cast<octomap::key_type>(32768 + iz));
}

/// Centre of cell (ix, iy, iz) at resolution res_m.
inline Eigen::Vector3d cellCentre(int ix, int iy, int iz, double res_m = 0.2) {
  return Eigen::Vector3d((ix + 0.5) * res_m, (iy + 0.5) * res_m, (iz + 0.5) * res_m);
}

inline void addBox(std::vector<octomap::OcTreeKey>& out, const CellBox& b) {
  for (int x = b.x0; x <= b.x1; ++x)
    for (int y = b.y0; y <= b.y1; ++y)
      for (int z = b.z0; z <= b.z1; ++z) out.push_back(cellKey(x, y, z));
}

/// The shell of a box grown by one cell (walls around a free box), minus the given
/// open faces: open[0..5] = -x, +x, -y, +y, -z, +z.
inline void addWalls(std::vector<octomap::OcTreeKey>& out, const CellBox& b,
                     const bool open[6]) {
  for (int x = b.x0 - 1; x <= b.x1 + 1; ++x)
    for (int y = b.y0 - 1; y <= b.y1 + 1; ++y)
      for (int z = b.z0 - 1; z <= b.z1 + 1; ++z) {
        const bool inside = x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1 && z >= b.z0 &&
                            z <= b.z1;
        if (inside) continue;
        if ((open[0] && x < b.x0) || (open[1] && x > b.x1) || (open[2] && y < b.y0) ||
            (open[3] && y > b.y1) || (open[4] && z < b.z0) || (open[5] && z > b.z1))
          continue;
        out.push_back(cellKey(x, y, z));
      }
}

}  // namespace mcq::explorer::testing
