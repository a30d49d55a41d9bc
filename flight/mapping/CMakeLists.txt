# flight/mapping: lidar scans -> OctoMap occupancy with change detection.
# Boost.Pool (header only) holds the octree's nodes (map_tree.cpp).
find_package(Boost 1.74 REQUIRED)
mcq_library(mcq_mapping
  SOURCES map_tree.cpp mapper.cpp scan_bricks.cpp voxel_filter.cpp
  PUBLIC_LIBS mcq_map_core mcq::octomap Eigen3::Eigen
  PRIVATE_LIBS mcq::pcl Boost::headers)
