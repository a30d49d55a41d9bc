# Unit tests and the benchmark of simulator/dynamics.
mcq_test(test_dynamics_params SOURCES test_params.cpp test_allocation.cpp LIBS mcq_dynamics)
mcq_test(test_dynamics_simulator SOURCES test_simulator.cpp LIBS mcq_dynamics)
mcq_bench(bench_dynamics SOURCES ../../bench/bench_dynamics.cpp LIBS mcq_dynamics)
