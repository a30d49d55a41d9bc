# flight/map_core: the keys, the hash map and the block index every map layer
# shares (mapping, explorer, planner). Header-mostly; depends on OctoMap's key
# type only, and on nothing else of the project.
mcq_library(mcq_map_core
  SOURCES key_set.cpp
  PUBLIC_LIBS mcq::octomap)
