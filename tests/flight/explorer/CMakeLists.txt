mcq_test(test_explorer SOURCES test_frontiers.cpp test_selection.cpp test_map_write.cpp test_segment_check.cpp test_view_point.cpp LIBS mcq_explorer
  LABELS unit)
mcq_bench(bench_frontiers SOURCES ../../bench/bench_frontiers.cpp LIBS mcq_explorer)
