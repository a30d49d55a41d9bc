# flight/explorer: incremental frontiers, clustering, D/I classification, selection.
mcq_library(mcq_explorer
  SOURCES cell_state.cpp frontier_detector.cpp frontier_store.cpp segment_check.cpp view_point.cpp explorer.cpp
  PUBLIC_LIBS mcq_map_core mcq_mapping Eigen3::Eigen)
