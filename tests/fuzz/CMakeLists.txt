# Fuzz targets: one LLVMFuzzerTestOneInput per parser and per DDS handler fed
# CDR bytes (docs/fuzzing.md). Two ways to build each one:
#   - in every build tree, linked with replay_main.cpp: a ctest smoke (tier
#     fuzz) runs the target on its seed corpus (corpus/<target>/) and on a
#     fixed set of mutations of each seed;
#   - in a clang tree configured with -DMCQ_FUZZ=ON (./mcq fuzz), linked with
#     libFuzzer under AddressSanitizer and UBSan, for real fuzzing.
function(mcq_fuzz_target name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${A_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${A_LIBS})
  target_compile_options(fuzz_${name} PRIVATE ${MCQ_WARNINGS})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE MCQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(MCQ_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    add_test(NAME fuzz.${name}_corpus_and_mutations
             COMMAND fuzz_${name} --mutations 300 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz.${name}_corpus_and_mutations PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  set_property(GLOBAL APPEND PROPERTY MCQ_FUZZ_TARGETS ${name})
endfunction()

mcq_fuzz_target(plan_yaml SOURCES fuzz_plan_yaml.cpp LIBS mcq_ground_plan)
mcq_fuzz_target(scenario_yaml SOURCES fuzz_scenario_yaml.cpp LIBS mcq_ground_plan)
mcq_fuzz_target(campaign_yaml SOURCES fuzz_campaign_yaml.cpp LIBS mcq_ground_plan)
mcq_fuzz_target(faults_yaml SOURCES fuzz_faults_yaml.cpp LIBS mcq_dictionary)
mcq_fuzz_target(vehicle_yaml SOURCES fuzz_vehicle_yaml.cpp LIBS mcq_dictionary)
mcq_fuzz_target(mcap_reader SOURCES fuzz_mcap_reader.cpp LIBS mcq_mcap_writer)
mcq_fuzz_target(plan_cdr SOURCES fuzz_plan_cdr.cpp LIBS mcq_msgs mcq_dictionary)
target_include_directories(fuzz_plan_cdr PRIVATE ${PROJECT_SOURCE_DIR}/idl)
if(TARGET mcq_flight_tuning)
  mcq_fuzz_target(tuning_yaml SOURCES fuzz_tuning_yaml.cpp LIBS mcq_flight_tuning)
  mcq_fuzz_target(flight_samples_cdr SOURCES fuzz_flight_samples_cdr.cpp LIBS mcq_flight_tuning mcq_onboard mcq_msgs mcq_dictionary)
  target_include_directories(fuzz_flight_samples_cdr PRIVATE ${PROJECT_SOURCE_DIR}/idl)
endif()
if(TARGET mcq_world)
  mcq_fuzz_target(world_yaml SOURCES fuzz_world_yaml.cpp LIBS mcq_world)
endif()
if(TARGET mcq_ground_report)
  mcq_fuzz_target(csv SOURCES fuzz_csv.cpp LIBS mcq_ground_report)
endif()

get_property(_fuzz GLOBAL PROPERTY MCQ_FUZZ_TARGETS)
string(REPLACE ";" "\n" _fuzz_lines "${_fuzz}")
file(WRITE ${PROJECT_BINARY_DIR}/fuzz-targets.txt "${_fuzz_lines}\n")

# The plan_cdr seeds from the shipped plans (run by hand; see the file).
if(NOT MCQ_FUZZ)
  add_executable(make_plan_cdr_seeds make_plan_cdr_seeds.cpp)
  target_link_libraries(make_plan_cdr_seeds PRIVATE mcq_dds mcq_ground_plan)
  add_executable(make_sample_cdr_seeds make_sample_cdr_seeds.cpp)
  target_link_libraries(make_sample_cdr_seeds PRIVATE mcq_dds)
endif()
