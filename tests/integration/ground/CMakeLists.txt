# mcq_ground over real Fast DDS: the real binary against a fake flight stack
# inside the test process (each test case its own process and DDS domain).
mcq_test(test_ground_cli
  SOURCES test_ground_cli.cpp test_ground_cli_trajectory.cpp fake_flight.cpp
  LIBS mcq_ground_app_dds mcq_ground_plan mcq_ground_report mcq_mission mcq::octomap mcq_test_keys
  LABELS integration TIMEOUT 120)
target_compile_definitions(test_ground_cli PRIVATE MCQ_GROUND_EXE="$<TARGET_FILE:mcq_ground>")
add_dependencies(test_ground_cli mcq_ground)

# The DDS-free pieces of ground/app (assembly, validation, rows, runner args).
mcq_test(test_ground_cli_units
  SOURCES test_ground_app_units.cpp test_run_progress.cpp test_slurm_scripts.cpp test_link_units.cpp
  LIBS mcq_ground_app_core mcq_ground_plan
  LABELS unit TIMEOUT 60)

# Store and forward without DDS: resequencer, CSV append, a restarted sink.
mcq_test(test_store_and_forward_units
  SOURCES test_store_and_forward_units.cpp
  LIBS mcq_ground_app_core mcq_ground_report
  LABELS unit TIMEOUT 60)

# Store and forward end to end: a recorder killed mid-mission and restarted
# finds every status and flight event exactly once and in order.
mcq_test(test_integration_recorder_restart
  SOURCES test_recorder_restart.cpp
  LIBS mcq_ground_app_core mcq_ground_report
  LABELS integration TIMEOUT 600)
target_compile_definitions(test_integration_recorder_restart PRIVATE
  MCQ_GROUND_EXE="$<TARGET_FILE:mcq_ground>" MCQ_SIM_EXE="$<TARGET_FILE:mcq_sim>"
  MCQ_FLIGHT_EXE="$<TARGET_FILE:mcq_flight>" MCQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_integration_recorder_restart mcq_ground mcq_sim mcq_flight)

# mcq_scenario's orchestration with stand-in sim/flight scripts (not a mission).
mcq_test(test_ground_cli_scenario
  SOURCES test_scenario_runner.cpp
  LIBS mcq_ground_app_core mcq_ground_plan
  LABELS integration TIMEOUT 120)
target_compile_definitions(test_ground_cli_scenario PRIVATE
  MCQ_GROUND_EXE="$<TARGET_FILE:mcq_ground>" MCQ_SCENARIO_EXE="$<TARGET_FILE:mcq_scenario>"
  MCQ_FLIGHT_EXE="$<TARGET_FILE:mcq_flight>")
add_dependencies(test_ground_cli_scenario mcq_ground mcq_scenario mcq_flight)

# mcq_sim and mcq_flight as podman containers, the ground on the host
# (docs/containers.md): a short mission must land.
mcq_test(test_integration_containers
  SOURCES test_containers.cpp
  LABELS integration TIMEOUT 1200)
target_include_directories(test_integration_containers PRIVATE ${PROJECT_SOURCE_DIR}/idl)  # dds/domain_lock.hpp
target_compile_definitions(test_integration_containers PRIVATE MCQ_SCENARIO_EXE="$<TARGET_FILE:mcq_scenario>")
add_dependencies(test_integration_containers mcq_scenario mcq_ground mcq_sim mcq_flight)

# The podman command lines of mcq_scenario --containers (no podman needed).
mcq_test(test_container_spec SOURCES test_container_spec.cpp LIBS mcq_ground_app_core LABELS unit TIMEOUT 60)

# mcq_campaign: two real short missions and a baseline CSV, one comparison.
mcq_test(test_integration_campaign
  SOURCES test_campaign.cpp
  LIBS mcq_ground_app_core mcq_ground_report
  LABELS integration TIMEOUT 900)
target_compile_definitions(test_integration_campaign PRIVATE MCQ_CAMPAIGN_EXE="$<TARGET_FILE:mcq_campaign>")
add_dependencies(test_integration_campaign mcq_campaign mcq_scenario mcq_ground mcq_sim mcq_flight)

# mcq_ground replay: a recorded short mission published again and recorded a
# second time, byte for byte (docs/mcap.md).
mcq_test(test_replay_topics SOURCES test_replay_topics.cpp LIBS mcq_ground_app_dds LABELS unit TIMEOUT 60)
mcq_test(test_integration_replay
  SOURCES test_replay.cpp
  LIBS mcq_ground_app_core
  LABELS integration TIMEOUT 900)
target_compile_definitions(test_integration_replay PRIVATE
  MCQ_GROUND_EXE="$<TARGET_FILE:mcq_ground>" MCQ_SCENARIO_EXE="$<TARGET_FILE:mcq_scenario>")
add_dependencies(test_integration_replay mcq_ground mcq_scenario mcq_sim mcq_flight)

# A mission over a ground link with 5 s delay and 5 % loss each way: the
# ground's processes in a network namespace of their own (root and iproute2;
# exit 77, skipped, without them; docs/ground-link.md).
add_test(NAME integration.ground_link_delay_and_loss
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ground_link_delay.sh ${PROJECT_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_SOURCE_DIR}/ground-link-delay.yaml $<TARGET_FILE:run_scenario_case>
                 ${PROJECT_BINARY_DIR}/test-runs/ground-link-delay)
set_tests_properties(integration.ground_link_delay_and_loss PROPERTIES
                     LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)
