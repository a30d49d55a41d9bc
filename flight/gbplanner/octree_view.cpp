#include "gbplanner/octree_view.hpp"

#include <cmath>

namespace mcq::gbplanner {

OctreeView::OctreeView(const octomap::OcTree& tree, double clearance_m) : tree_(tree) {
  const double res = tree.getResolution();
  const double r = clearance_m + 0.5 * res;
  const int reach = static_cast<int>(std::ceil(r / res));
  for (int x = -reach; x <= reach; ++x)
    for (int y = -reach; y <= reach; ++y)
      for (int z = -reach; z <= reach; ++z)
        if (res * std::sqrt(static_cast<double>(x * x + y * y + z * z)) < r) offsets_.emplace_back(x, y, z);
}

Occupancy OctreeView::state(const Eigen::Vector3d& p_W) {
  const octomap::OcTreeNode* n = tree_.search(p_W.x(), p_W.y(), p_W.z());
  if (n == nullptr) return Occupancy::Unknown;
  return tree_.isNodeOccupied(n) ? Occupancy::Occupied : Occupancy::Free;
}

bool OctreeView::fits(const Eigen::Vector3d& p_W) {
  if (state(p_W) != Occupancy::Free) return false;
  octomap::OcTreeKey k;
  if (!tree_.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), k)) return false;
  for (const auto& o : offsets_) {
    const octomap::OcTreeKey q(static_cast<octomap::key_type>(k[0] + o.x()), static_cast<octomap::key_type>(k[1] + o.y()),
                               static_cast<octomap::key_type>(k[2] + o.z()));
    const octomap::OcTreeNode* n = tree_.search(q);
    if (n != nullptr && tree_.isNodeOccupied(n)) return false;
  }
  return true;
}

}  // namespace mcq::gbplanner
