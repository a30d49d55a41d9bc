# mcq_flight: the flight process (DDS layer around mcq_autonomy).
add_library(mcq_flight_node STATIC flight_node.cpp)
target_include_directories(mcq_flight_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcq_flight_node PUBLIC mcq_autonomy mcq_dds spdlog::spdlog Threads::Threads)
target_compile_options(mcq_flight_node PRIVATE ${MCQ_WARNINGS})

add_executable(mcq_flight main.cpp)
target_link_libraries(mcq_flight PRIVATE mcq_flight_node CLI11::CLI11)
target_compile_options(mcq_flight PRIVATE ${MCQ_WARNINGS})
