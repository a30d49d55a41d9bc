# mcq_flight: the flight process (DDS layer around mcq_onboard).
# The clock has no DDS include, so it is tested alone (tests/flight/app).
add_library(mcq_flight_clock STATIC clock.cpp)
target_include_directories(mcq_flight_clock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(mcq_flight_clock PRIVATE ${MCQ_WARNINGS})

# The tuning file (YAML) over the library configurations; no DDS either.
add_library(mcq_flight_tuning STATIC flight_tuning.cpp)
target_include_directories(mcq_flight_tuning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcq_flight_tuning PUBLIC mcq_autonomy PRIVATE yaml-cpp)
target_compile_options(mcq_flight_tuning PRIVATE ${MCQ_WARNINGS})

add_library(mcq_flight_node STATIC flight_node.cpp)
target_include_directories(mcq_flight_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcq_flight_node PUBLIC mcq_flight_clock mcq_onboard mcq_dds mcq_tool spdlog::spdlog Threads::Threads)
target_compile_options(mcq_flight_node PRIVATE ${MCQ_WARNINGS})

add_executable(mcq_flight main.cpp)
target_link_libraries(mcq_flight PRIVATE mcq_flight_node mcq_flight_tuning mcq_tool)
target_compile_options(mcq_flight PRIVATE ${MCQ_WARNINGS})
