#include "world/map_check.hpp"

#include <cmath>
#include <fstream>
#include <memory>

#include <octomap/OcTree.h>

namespace mcq::world {

MapCheck checkMap(const World& w, const std::string& map_bt, double depth_m) {
  const CaveModel* m = w.caveModel();
  if (m == nullptr) throw WorldError("map check: '" + w.name() + "' is a mesh world (needs a YAML world)");
  if (!std::ifstream(map_bt).good()) throw WorldError("map check: cannot read '" + map_bt + "'");
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(map_bt)) throw WorldError("map check: '" + map_bt + "' is not an OctoMap .bt file");
  const double res = tree.getResolution();
  MapCheck c;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) continue;
    // A pruned leaf stands for n^3 cells of the map's resolution.
    const double size = it.getSize();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const Eigen::Vector3d corner(it.getX() - 0.5 * size, it.getY() - 0.5 * size, it.getZ() - 0.5 * size);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d p = corner + res * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          ++c.free_voxels;
          if (m->isFree(p) || m->inSky(p)) continue;
          const double d = w.distanceToSurface(p, 20.0);
          if (d <= depth_m) continue;
          ++c.free_in_rock;
          if (d > c.deepest_m) {
            c.deepest_m = d;
            c.deepest_W = p;
          }
        }
  }
  return c;
}

}  // namespace mcq::world
