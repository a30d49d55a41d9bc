# The study harness (./mcq study, ground/report/study.py, docs/study.md).
find_program(MCQ_STUDY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MCQ_STUDY_PYTHON)
  find_program(MCQ_STUDY_PYTHON NAMES python3)
endif()
# The study file's checks, the budget plan, the aggregation and the results
# checker on folders built by hand (no flight): seconds.
add_test(NAME study.unit
         COMMAND ${MCQ_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_study.py)
set_tests_properties(study.unit PROPERTIES LABELS "study;unit" TIMEOUT 120
                     ENVIRONMENT "MCQ_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# A test-sized study flown for real: 1 world x 2 strategies x 1 seed x 40 s,
# then the results folder checked for completeness and consistency.
add_test(NAME study.test_sized
         COMMAND ${MCQ_STUDY_PYTHON} ${PROJECT_SOURCE_DIR}/ground/report/study.py
                 --config ${CMAKE_CURRENT_SOURCE_DIR}/study-test.yaml
                 --out ${PROJECT_BINARY_DIR}/study-runs/test-sized --bin-dir ${PROJECT_BINARY_DIR}/bin --fresh)
set_tests_properties(study.test_sized PROPERTIES LABELS "study;scenario" TIMEOUT 1200)
