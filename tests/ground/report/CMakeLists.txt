mcq_test(test_ground_report SOURCES test_csv_recorder.cpp test_status_line.cpp test_expectations.cpp test_run_metrics.cpp
  test_configuration_stats.cpp test_soak_check.cpp
  LIBS mcq_ground_report LABELS unit)
# Runs python3 + matplotlib: a few seconds.
mcq_test(test_ground_report_html SOURCES test_build_report.cpp test_compare_runs.cpp
  LIBS mcq_ground_report LABELS unit TIMEOUT 120)
mcq_test(test_map_coverage SOURCES test_map_coverage.cpp LIBS mcq_map_coverage mcq::octomap LABELS unit)
# The report's 3-D view (three.js inlined) in headless Chromium: loads without
# script errors, draws a canvas that is not blank (exit 77: skipped, naming why).
find_program(MCQ_REPORT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME integration.report_3d_view_in_headless_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_report_3d.sh ${MCQ_REPORT_PYTHON}
                 ${PROJECT_SOURCE_DIR}/ground/report/make_report.py ${PROJECT_BINARY_DIR}/web/node_modules)
set_tests_properties(integration.report_3d_view_in_headless_chromium PROPERTIES
                     LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)
