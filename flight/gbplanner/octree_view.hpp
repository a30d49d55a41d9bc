#pragma once
// MapView over a plain OctoMap OcTree: states by node search, the clearance
// by testing every cell centre within clearance + half a cell (the D*+ cost
// layer's rule: the wall surface lies half a cell in front of a cell's
// centre). Simple and exact; the flight uses the D*+ cost layer instead,
// which answers the same question from its distance layer.
#include <vector>

#include <octomap/OcTree.h>

#include "gbplanner/map_view.hpp"

namespace mcq::gbplanner {

class OctreeView final : public MapView {
 public:
  OctreeView(const octomap::OcTree& tree, double clearance_m);
  double resolution() const override { return tree_.getResolution(); }
  Occupancy state(const Eigen::Vector3d& p_W) override;
  bool fits(const Eigen::Vector3d& p_W) override;

 private:
  const octomap::OcTree& tree_;
  std::vector<Eigen::Vector3i> offsets_;  // cells whose centre is within the clearance radius
};

}  // namespace mcq::gbplanner
