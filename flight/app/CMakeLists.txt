# mcq_flight: the flight process (DDS layer around mcq_autonomy).
# The clock has no DDS include, so it is tested alone (tests/flight/app).
add_library(mcq_flight_clock STATIC clock.cpp)
target_include_directories(mcq_flight_clock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(mcq_flight_clock PRIVATE ${MCQ_WARNINGS})

add_library(mcq_flight_node STATIC flight_node.cpp)
target_include_directories(mcq_flight_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcq_flight_node PUBLIC mcq_flight_clock mcq_autonomy mcq_dds spdlog::spdlog Threads::Threads)
target_compile_options(mcq_flight_node PRIVATE ${MCQ_WARNINGS})

add_executable(mcq_flight main.cpp)
target_link_libraries(mcq_flight PRIVATE mcq_flight_node CLI11::CLI11)
target_compile_options(mcq_flight PRIVATE ${MCQ_WARNINGS})
