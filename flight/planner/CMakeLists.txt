# flight/planner: D*+ (D* Lite with unknown-space and risk costs) and an A*
# baseline on OctoMap. Pure C++, no DDS.
mcq_library(mcq_planner
  SOURCES cost_map.cpp path_builder.cpp astar.cpp dstar_plus.cpp
  PUBLIC_LIBS mcq_map_core mcq::octomap Eigen3::Eigen)
