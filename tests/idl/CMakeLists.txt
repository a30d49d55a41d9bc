# The interface model: typed topics, the topology and its document.
mcq_test(test_idl_topics SOURCES test_typed_topics.cpp test_topology.cpp LIBS mcq_dds LABELS unit)

# A reader of the wrong type must not compile: two objects outside the default
# build, from one file, built by the test (the right pairing must build, the
# wrong one must fail on the reader call: the clock topic is not an IMU topic).
foreach(variant right wrong)
  add_library(mcq_typed_topic_${variant} OBJECT EXCLUDE_FROM_ALL compile_check/typed_topic_pairing.cpp)
  target_link_libraries(mcq_typed_topic_${variant} PRIVATE mcq_dds)
  target_compile_options(mcq_typed_topic_${variant} PRIVATE -fdiagnostics-color=never)
  add_test(NAME compile.typed_topic_${variant}_pairing
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target mcq_typed_topic_${variant})
  # One build of the tree at a time.
  set_tests_properties(compile.typed_topic_${variant}_pairing PROPERTIES
    LABELS compile RESOURCE_LOCK mcq_build_tree TIMEOUT 300)
endforeach()
target_compile_definitions(mcq_typed_topic_wrong PRIVATE MCQ_PAIR_WRONG_TYPE)
set_tests_properties(compile.typed_topic_wrong_pairing PROPERTIES
  PASS_REGULAR_EXPRESSION "error: cannot convert [^\n]*Topic<mcq::msg::SimClock>[^\n]* to [^\n]*Topic<mcq::msg::ImuSample>")

add_subdirectory(dictionary)

# The lockstep handshake's round trip between two processes, with and without
# DDS-Security (docs/performance.md); a plain program, not a benchmark of ./mcq bench.
add_executable(mcq_lockstep_rtt ../bench/lockstep_rtt.cpp)
target_link_libraries(mcq_lockstep_rtt PRIVATE mcq_dds CLI11::CLI11)
target_compile_options(mcq_lockstep_rtt PRIVATE ${MCQ_WARNINGS})
