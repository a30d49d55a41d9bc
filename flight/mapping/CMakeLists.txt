# flight/mapping: lidar scans -> OctoMap occupancy with change detection.
mcq_library(mcq_mapping
  SOURCES flat_key_set.cpp map_tree.cpp mapper.cpp scan_bricks.cpp voxel_filter.cpp
  PUBLIC_LIBS mcq::octomap Eigen3::Eigen
  PRIVATE_LIBS mcq::pcl)
