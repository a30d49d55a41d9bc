# flight/gbplanner: a graph-based exploration planner after GBPlanner (Dang et
# al. 2020), the paper's comparison baseline (docs/baselines.md). Plain C++.
mcq_library(mcq_gbplanner
  SOURCES graph.cpp gain.cpp edge_check.cpp octree_view.cpp local_graph.cpp global_graph.cpp graph_planner.cpp
  PUBLIC_LIBS mcq::octomap Eigen3::Eigen)
