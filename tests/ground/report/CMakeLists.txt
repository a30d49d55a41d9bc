mcq_test(test_ground_report SOURCES test_csv_recorder.cpp test_status_line.cpp test_expectations.cpp test_run_metrics.cpp
  test_configuration_stats.cpp
  LIBS mcq_ground_report LABELS unit)
# Runs python3 + matplotlib: a few seconds.
mcq_test(test_ground_report_html SOURCES test_build_report.cpp test_compare_runs.cpp
  LIBS mcq_ground_report LABELS unit TIMEOUT 120)
mcq_test(test_map_coverage SOURCES test_map_coverage.cpp LIBS mcq_map_coverage mcq::octomap LABELS unit)
