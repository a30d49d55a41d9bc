# mcq_sim over real Fast DDS, as a separate process.
mcq_test(test_integration_sim SOURCES test_sim_dds.cpp LIBS mcq_dds mcq_test_keys Eigen3::Eigen
  LABELS integration TIMEOUT 400)
target_compile_definitions(test_integration_sim PRIVATE MCQ_SIM_BIN="$<TARGET_FILE:mcq_sim>")
add_dependencies(test_integration_sim mcq_sim)
