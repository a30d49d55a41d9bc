# flight/autonomy: the flight stack as plain C++ (mission executive, reference
# generator, flight record, control chain, exploration pipeline, mission log).
# The DDS wiring is flight/app.
mcq_library(mcq_autonomy
  SOURCES flight_stack.cpp mission_executive.cpp reference_generator.cpp flight_record.cpp
          exploration_pipeline.cpp path_follower.cpp mission_log.cpp trajectory.cpp execution_gate.cpp
          goal_strategy.cpp incremental_frontier_strategy.cpp nearest_frontier_strategy.cpp graph_based_strategy.cpp
  PUBLIC_LIBS mcq_control mcq_mission mcq_mapping mcq_explorer mcq_planner mcq_gbplanner Eigen3::Eigen)
