# Unit tests and the benchmark of simulator/dynamics.
mcq_test(test_dynamics_params SOURCES test_params.cpp test_allocation.cpp LIBS mcq_dynamics LABELS unit dynamics)
target_compile_definitions(test_dynamics_params PRIVATE
  MCQ_DYNAMICS_PARAMS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../simulator/dynamics/params")
mcq_test(test_dynamics_simulator SOURCES test_simulator.cpp LIBS mcq_dynamics LABELS unit dynamics)
mcq_bench(bench_dynamics SOURCES ../../bench/bench_dynamics.cpp LIBS mcq_dynamics)
