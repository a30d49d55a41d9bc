#pragma once
// Hand-built octrees for the planner tests (0.2 m map; planner at 0.4 m).
#include <Eigen/Core>
#include <vector>

#include <octomap/OcTree.h>

namespace mcq::planner::test {

// Sets every 0.2 m voxel whose centre lies in [lo, hi) and records its key.
inline void fillBox(octomap::OcTree& t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                    bool occupied, std::vector<octomap::OcTreeKey>* keys = nullptr) {
  const double r = t.getResolution();
  for (double x = lo.x() + 0.5 * r; x < hi.x(); x += r)
    for (double y = lo.y() + 0.5 * r; y < hi.y(); y += r)
      for (double z = lo.z() + 0.5 * r; z < hi.z(); z += r) {
        const octomap::OcTreeKey k = t.coordToKey(x, y, z);
        // Fixed log-odds so edits are exact and repeatable.
        t.setNodeValue(k, occupied ? 2.0f : -2.0f);
        if (keys) keys->push_back(k);
      }
}

// (No helper that deletes voxels: OcTree::deleteNode of a last child trips an
// assertion in Debian's octomap 1.9, and the mapper never deletes.)

// Occupied slabs `wall` thick around the box [lo, hi) (the inside untouched).
inline void makeShell(octomap::OcTree& t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                      double wall = 0.4) {
  const double w = wall;
  using V = Eigen::Vector3d;
  fillBox(t, V(lo.x() - w, lo.y() - w, lo.z() - w), V(hi.x() + w, hi.y() + w, lo.z()), true);
  fillBox(t, V(lo.x() - w, lo.y() - w, hi.z()), V(hi.x() + w, hi.y() + w, hi.z() + w), true);
  fillBox(t, V(lo.x() - w, lo.y() - w, lo.z()), V(hi.x() + w, lo.y(), hi.z()), true);
  fillBox(t, V(lo.x() - w, hi.y(), lo.z()), V(hi.x() + w, hi.y() + w, hi.z()), true);
  fillBox(t, V(lo.x() - w, lo.y(), lo.z()), V(lo.x(), hi.y(), hi.z()), true);
  fillBox(t, V(hi.x(), lo.y(), lo.z()), V(hi.x() + w, hi.y(), hi.z()), true);
}

// A closed room: free interior [lo, hi), occupied shell `wall` thick.
inline void makeRoom(octomap::OcTree& t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                     double wall = 0.4) {
  const Eigen::Vector3d w(wall, wall, wall);
  fillBox(t, lo - w, hi + w, true);
  fillBox(t, lo, hi, false);
}

}  // namespace mcq::planner::test
