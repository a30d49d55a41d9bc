mcq_test(test_planner_cost_map SOURCES test_cost_map.cpp LIBS mcq_planner LABELS planner)
mcq_test(test_planner_paths SOURCES test_paths.cpp LIBS mcq_planner LABELS planner)
mcq_test(test_planner_dstar SOURCES test_dstar.cpp LIBS mcq_planner LABELS planner)
mcq_bench(bench_dstar SOURCES ../../bench/bench_dstar.cpp LIBS mcq_planner)
