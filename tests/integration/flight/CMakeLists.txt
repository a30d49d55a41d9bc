# Whole missions over real Fast DDS: mcq_sim and mcq_flight as processes,
# the test as the ground station.
add_library(mcq_mission_harness STATIC mission_harness.cpp)
target_link_libraries(mcq_mission_harness PUBLIC mcq_dds mcq_mission Eigen3::Eigen)
target_compile_definitions(mcq_mission_harness PRIVATE
  MCQ_SIM_BIN="$<TARGET_FILE:mcq_sim>" MCQ_FLIGHT_BIN="$<TARGET_FILE:mcq_flight>")
add_dependencies(mcq_mission_harness mcq_sim mcq_flight)

mcq_test(test_integration_flight SOURCES test_flight_waypoints.cpp LIBS mcq_mission_harness mcq_test_keys
  LABELS integration TIMEOUT 900)

mcq_test(test_integration_exploration SOURCES test_exploration_two_branch.cpp
  LIBS mcq_mission_harness mcq_test_keys mcq_map_coverage LABELS integration TIMEOUT 1200)
target_compile_definitions(test_integration_exploration PRIVATE MCQ_SIM_BIN="$<TARGET_FILE:mcq_sim>")

# Energy-aware return in a tube too long for a small battery.
mcq_test(test_integration_energy_return SOURCES test_energy_return.cpp LIBS mcq_mission_harness mcq_test_keys
  LABELS integration TIMEOUT 1000)
# Over DDS: the control manoeuvres (trajectory plan) and bad samples / scan loss.
mcq_test(test_integration_control SOURCES test_control_manoeuvres.cpp LIBS mcq_mission_harness mcq_test_keys mcq_control
  LABELS integration TIMEOUT 900)
mcq_test(test_integration_bad_samples SOURCES test_bad_samples.cpp LIBS mcq_mission_harness mcq_test_keys
  LABELS integration TIMEOUT 1200)
# DDS-Security: participants without the mission's credentials, identities
# writing outside their role, replayed and stale commands (docs/security.md).
mcq_test(test_integration_security SOURCES test_security.cpp LIBS mcq_mission_harness mcq_test_keys
  LABELS integration TIMEOUT 900)
target_compile_definitions(test_integration_security PRIVATE
  MCQ_CYCLONE_INTRUDER="$<TARGET_FILE:mcq_cyclone_intruder>")
add_dependencies(test_integration_security mcq_cyclone_intruder)
