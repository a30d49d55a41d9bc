# mcq_sim: the simulator process (DDS layer around mcq_sim_engine).
add_library(mcq_sim_node STATIC sim_node.cpp)
target_include_directories(mcq_sim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcq_sim_node PUBLIC mcq_sim_engine mcq_dds mcq_tool spdlog::spdlog)
target_compile_options(mcq_sim_node PRIVATE ${MCQ_WARNINGS})

add_executable(mcq_sim main.cpp)
target_link_libraries(mcq_sim PRIVATE mcq_sim_node mcq_tool)
target_compile_options(mcq_sim PRIVATE ${MCQ_WARNINGS})
