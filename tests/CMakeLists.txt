# Unit tests mirror the source tree; integration/ and scenarios/ run the
# real processes over Fast DDS; bench/ holds the Google Benchmark programs
# (each registered by the test folder of its component).
foreach(dir simulator/dynamics simulator/world simulator/sensors simulator/faults simulator/engine
            flight/mission flight/control flight/mapping flight/explorer flight/planner
            flight/autonomy flight/app ground/plan ground/report integration scenarios study)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt
     AND (MCQ_ONLY STREQUAL "" OR "${dir}" IN_LIST MCQ_ONLY))
    add_subdirectory(${dir})
  endif()
endforeach()

# The ./mcq entry point's conventions (help, exit codes, set-up without root).
add_test(NAME mcq_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_mcq_script.sh)
set_tests_properties(mcq_script PROPERTIES LABELS "unit")
