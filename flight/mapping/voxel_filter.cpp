#include "mapping/voxel_filter.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace mcq::mapping {

void voxelFilter(const std::vector<Eigen::Vector3f>& in, float leaf_m,
                 std::vector<Eigen::Vector3f>& out) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) (*cloud)[i].getVector3fMap() = in[i];
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  grid.setLeafSize(leaf_m, leaf_m, leaf_m);
  pcl::PointCloud<pcl::PointXYZ> filtered;
  grid.filter(filtered);
  out.clear();
  out.reserve(filtered.size());
  for (const auto& p : filtered) out.emplace_back(p.x, p.y, p.z);
}

}  // namespace mcq::mapping
