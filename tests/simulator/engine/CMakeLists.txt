mcq_test(test_sim_engine SOURCES test_simulation.cpp LIBS mcq_sim_engine LABELS unit simulator)
mcq_bench(bench_simulation SOURCES ../../bench/bench_simulation.cpp LIBS mcq_sim_engine)
