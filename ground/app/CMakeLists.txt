# ground/app: the ground-station processes.
#   mcq_ground   -- the operator CLI (validate/upload/commands/watch/record/map/report)
#   mcq_scenario -- the mission runner (starts mcq_sim, mcq_flight, mcq_ground)
#   mcq_campaign -- several scenario runs, then their comparison
#   mcq_link_delay -- the link's delay line where the kernel has no netem (docs/ground-link.md)
# Logic lives in small classes here; the DDS messages meet plain structs only
# in convert.hpp. See docs/ground-station.md.

# DDS-free pieces (unit-tested without a DDS peer).
mcq_library(mcq_ground_app_core
  SOURCES
    telemetry.cpp
    map_assembler.cpp
    record_sink.cpp
    process.cpp
    container_spec.cpp
    scenario_runner.cpp
    campaign_runner.cpp
    slurm_submit.cpp
    run_progress.cpp
    link_namespace.cpp
  PUBLIC_LIBS mcq_ground_report mcq_dictionary mcq_tool mcq_dds_security Eigen3::Eigen
  PRIVATE_LIBS nlohmann_json::nlohmann_json)
# dds/domain_lock.hpp (header-only, no Fast DDS): the runner reserves its domain.
target_include_directories(mcq_ground_app_core PUBLIC ${PROJECT_SOURCE_DIR}/idl)

# The Foxglove WebSocket server (websocketpp on standalone asio, no DDS): the
# transport of `mcq_ground view` (docs/foxglove.md).
find_path(MCQ_WEBSOCKETPP_INCLUDE websocketpp/server.hpp REQUIRED)
find_path(MCQ_ASIO_INCLUDE asio.hpp REQUIRED)
mcq_library(mcq_ground_foxglove_server
  SOURCES foxglove_server.cpp
  PUBLIC_LIBS mcq_foxglove
  PRIVATE_LIBS Threads::Threads)
target_include_directories(mcq_ground_foxglove_server SYSTEM PRIVATE ${MCQ_WEBSOCKETPP_INCLUDE} ${MCQ_ASIO_INCLUDE})

# The DDS operations of the ground station.
mcq_library(mcq_ground_app_dds
  SOURCES
    ground_client.cpp
    recorder.cpp
    replayer.cpp
    watcher.cpp
    viewer.cpp
  PUBLIC_LIBS mcq_ground_app_core mcq_dds mcq_mcap_writer mcq_idl_schemas mcq_ground_foxglove_server)

# OctoMap + PCL in one translation unit (see McqDependencies for pcl_io).
mcq_library(mcq_ground_map_export
  SOURCES map_export.cpp
  PRIVATE_LIBS mcq::octomap mcq::pcl_io)

add_executable(mcq_ground main_ground.cpp)
target_link_libraries(mcq_ground PRIVATE mcq_ground_app_dds mcq_ground_map_export mcq_ground_plan
                                         mcq_ground_report mcq_map_coverage mcq_tool)
target_compile_options(mcq_ground PRIVATE ${MCQ_WARNINGS})

add_executable(mcq_scenario main_scenario.cpp)
target_link_libraries(mcq_scenario PRIVATE mcq_ground_app_core mcq_ground_plan mcq_tool)
target_compile_options(mcq_scenario PRIVATE ${MCQ_WARNINGS})

add_executable(mcq_campaign main_campaign.cpp)
target_link_libraries(mcq_campaign PRIVATE mcq_ground_app_core mcq_ground_plan mcq_tool)
target_compile_options(mcq_campaign PRIVATE ${MCQ_WARNINGS})

add_executable(mcq_link_delay main_link_delay.cpp)
target_link_libraries(mcq_link_delay PRIVATE mcq_tool)
target_include_directories(mcq_link_delay PRIVATE ${PROJECT_SOURCE_DIR}/ground)
target_compile_options(mcq_link_delay PRIVATE ${MCQ_WARNINGS})
# mcq_scenario starts it from its own folder for a run with link conditions.
add_dependencies(mcq_scenario mcq_link_delay)
