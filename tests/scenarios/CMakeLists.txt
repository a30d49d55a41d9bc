# Hardware-in-the-loop style scenarios: each *.yaml here is one test case
# (world, plan, seed, faults injected by the simulator, expectations), flown
# end to end by mcq_scenario with mcq_sim, mcq_flight and mcq_ground as
# separate processes over Fast DDS. Run dirs: build/scenario-runs/<name>.
add_executable(run_scenario_case run_scenario_case.cpp)
target_compile_options(run_scenario_case PRIVATE ${MCQ_WARNINGS})
target_include_directories(run_scenario_case PRIVATE ${PROJECT_SOURCE_DIR}/idl)  # dds/domain_lock.hpp
add_dependencies(run_scenario_case mcq_scenario mcq_sim mcq_flight mcq_ground)

file(GLOB scenario_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
foreach(f ${scenario_files})
  get_filename_component(name ${f} NAME_WE)
  add_test(NAME scenario.${name}
           COMMAND run_scenario_case ${PROJECT_BINARY_DIR}/bin ${f} ${PROJECT_BINARY_DIR}/scenario-runs/${name})
  set_tests_properties(scenario.${name} PROPERTIES LABELS scenario TIMEOUT 900)
endforeach()
