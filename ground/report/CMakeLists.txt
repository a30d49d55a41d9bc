# ground/report: run recording (CSV), the `mcq_ground watch` status line and
# the mission report (make_report.py, matplotlib). See docs/ground.md.
mcq_library(mcq_ground_report
  SOURCES
    csv_recorder.cpp
    run_files.cpp
    status_line.cpp
    report.cpp
    csv_reader.cpp
    expectations.cpp
    script_runner.cpp
    run_metrics.cpp
    comparison.cpp
    configuration_stats.cpp
    soak_check.cpp
  PUBLIC_LIBS mcq_ground_plan)
# Default location of the drawing script: next to this file in the source tree,
# and a copy in the build tree's share/mcq for installed-style runs.
foreach(script make_report.py make_comparison.py report_common.py)
  configure_file(${script} ${PROJECT_BINARY_DIR}/share/mcq/${script} COPYONLY)
endforeach()
foreach(script view3d.py view3d.js)
  configure_file(${script} ${PROJECT_BINARY_DIR}/share/mcq/${script} COPYONLY)
endforeach()
# three.js for the report's 3-D view (pinned in web/package-lock.json),
# installed into build/web at build time and inlined into each report.html.
find_program(MCQ_NPM npm)
set(MCQ_WEB_DIR ${PROJECT_BINARY_DIR}/web)
add_custom_command(OUTPUT ${MCQ_WEB_DIR}/install.stamp
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/web -DDIR=${MCQ_WEB_DIR} -DNPM=${MCQ_NPM}
          "-DUSER=reports will have no 3-D view" -P ${PROJECT_SOURCE_DIR}/tests/node/npm_ci.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
          ${PROJECT_SOURCE_DIR}/tests/node/npm_ci.cmake
  COMMENT "npm ci: three.js for the report's 3-D view" VERBATIM)
add_custom_target(mcq_web_packages ALL DEPENDS ${MCQ_WEB_DIR}/install.stamp)
target_compile_definitions(mcq_ground_report PRIVATE
  MCQ_WEB_DIR_DEFAULT="${MCQ_WEB_DIR}/node_modules"
  MCQ_REPORT_SCRIPT_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/make_report.py"
  MCQ_COMPARISON_SCRIPT_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/make_comparison.py")
# Coverage of flight maps against the simulator's truth (OctoMap), apart from
# the report library so that only its users compile and link OctoMap.
mcq_library(mcq_map_coverage
  SOURCES map_coverage.cpp
  PRIVATE_LIBS mcq::octomap)
