mcq_test(test_autonomy_trajectory SOURCES test_trajectory.cpp LIBS mcq_autonomy LABELS unit)
mcq_test(test_autonomy_execution_gate SOURCES test_execution_gate.cpp LIBS mcq_autonomy LABELS unit)
mcq_test(test_autonomy_estimate_loss SOURCES test_flight_stack_estimate_loss.cpp LIBS mcq_autonomy LABELS unit)
mcq_test(test_autonomy_landing SOURCES test_flight_stack_landing.cpp LIBS mcq_autonomy LABELS unit)
mcq_test(test_autonomy_direction_of_travel SOURCES test_direction_of_travel.cpp LIBS mcq_autonomy LABELS unit)
target_include_directories(test_autonomy_direction_of_travel PRIVATE ${PROJECT_SOURCE_DIR}/tests/flight/explorer)
mcq_test(test_autonomy_goal_progress SOURCES test_goal_progress.cpp LIBS mcq_autonomy LABELS unit)
mcq_test(test_autonomy_return_speed SOURCES test_flight_stack_return_speed.cpp LIBS mcq_autonomy LABELS unit)
# Holds and path following in narrow tubes against the simulator (no DDS).
if(TARGET mcq_sim_engine)
  mcq_test(test_autonomy_apf_hold SOURCES test_apf_hold.cpp LIBS mcq_autonomy mcq_sim_engine LABELS closed-loop)
endif()
# Goal strategies (docs/baselines.md) on hand-built maps.
mcq_test(test_autonomy_strategies SOURCES test_nearest_frontier.cpp test_graph_based_strategy.cpp test_incremental_frontier.cpp LIBS mcq_autonomy LABELS unit)
target_include_directories(test_autonomy_strategies PRIVATE ${PROJECT_SOURCE_DIR}/tests/flight/explorer)
# The exploration step's copy for the live view (docs/foxglove.md).
mcq_test(test_autonomy_exploration_view SOURCES test_exploration_view.cpp LIBS mcq_autonomy LABELS unit)
