# Unit tests mirror the source tree; integration/ and scenarios/ run the
# real processes over Fast DDS; bench/ holds the Google Benchmark programs
# (each registered by the test folder of its component). Every test carries
# one tier label (MCQ_TEST_TIERS, cmake/McqOptions.cmake).
# Test binaries that take part in DDS link mcq_test_keys: a key folder for the
# build tree's tests (build/test-keys), made on first use, in $MCQ_KEYS.
add_library(mcq_test_keys OBJECT support/test_keys.cpp)
target_link_libraries(mcq_test_keys PUBLIC mcq_dds_security GTest::gtest)
target_compile_definitions(mcq_test_keys PRIVATE MCQ_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_compile_options(mcq_test_keys PRIVATE ${MCQ_WARNINGS})

foreach(dir idl simulator/dynamics simulator/world simulator/sensors simulator/engine
            flight/map_core flight/mission flight/control flight/mapping flight/explorer flight/planner flight/gbplanner
            flight/autonomy flight/onboard flight/app ground/plan ground/report ground/mcap ground/foxglove node integration scenarios campaigns study fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt
     AND (MCQ_ONLY STREQUAL "" OR "${dir}" IN_LIST MCQ_ONLY))
    add_subdirectory(${dir})
  endif()
endforeach()

# The ./mcq entry point's conventions (help, exit codes, set-up without root).
add_test(NAME mcq_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_mcq_script.sh)
set_tests_properties(mcq_script PROPERTIES LABELS "unit")
# Every program's --version, --help and exit codes (README, "Exit codes").
add_test(NAME tools.conventions
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_tool_conventions.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(tools.conventions PROPERTIES LABELS "unit" TIMEOUT 120)
# Two lockstep runs of one scenario: every file but machine.txt and logs/ the same.
add_test(NAME scenario.every_file_the_same_for_a_seed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_run_determinism.sh ${PROJECT_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/nominal-straight.yaml)
set_tests_properties(scenario.every_file_the_same_for_a_seed PROPERTIES LABELS "scenario" TIMEOUT 600)

# Every test of the tree (those added by add_test directly too) has a tier.
find_program(MCQ_PYTHON3 python3 REQUIRED)
add_test(NAME tiers.every_test_has_one_tier
         COMMAND ${MCQ_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_tiers.py ${CMAKE_CTEST_COMMAND}
                 ${PROJECT_BINARY_DIR} ${MCQ_TEST_TIERS})
set_tests_properties(tiers.every_test_has_one_tier PROPERTIES LABELS unit TIMEOUT 60)

# No dependency arrow runs back up: idl/ uses nothing above it, and flight/,
# simulator/ and ground/ use only idl/ beside themselves (includes and links).
add_test(NAME layering.no_dependency_runs_back_up
         COMMAND ${MCQ_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/link-graph.txt)
add_test(NAME layering.the_check_finds_upward_arrows
         COMMAND ${MCQ_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --self-test)
set_tests_properties(layering.no_dependency_runs_back_up layering.the_check_finds_upward_arrows
                     PROPERTIES LABELS unit TIMEOUT 60)
