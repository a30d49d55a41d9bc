mcq_test(test_mapping SOURCES test_mapper.cpp test_scan_bricks.cpp LIBS mcq_mapping
  LABELS unit)
mcq_bench(bench_mapping SOURCES ../../bench/bench_mapping.cpp LIBS mcq_mapping)
