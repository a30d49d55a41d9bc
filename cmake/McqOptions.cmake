# Compiler flags, ccache and the helpers every component uses to declare
# libraries, tests and benchmarks the same way.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG")

find_program(MCQ_CCACHE ccache)
if(MCQ_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MCQ_CCACHE})
endif()

set(MCQ_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# A libFuzzer tree (./mcq fuzz: clang, -DMCQ_FUZZ=ON): every object with the
# fuzzer's coverage and AddressSanitizer + UBSan; tests/fuzz links the targets
# with libFuzzer's main.
option(MCQ_FUZZ "Build the fuzz targets with libFuzzer (clang only)" OFF)
if(MCQ_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# mcq_library(NAME SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# A plain C++ library of one component; its headers are included as
# "<component>/<header>.hpp" from the component's parent directory.
function(mcq_library name)
  cmake_parse_arguments(A "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${name} PUBLIC ${A_PUBLIC_LIBS} PRIVATE ${A_PRIVATE_LIBS})
  target_compile_options(${name} PRIVATE ${MCQ_WARNINGS})
endfunction()

# Test tiers: every ctest test carries exactly one of these labels (other
# labels, e.g. the component's, may come beside it). ./mcq test --quick runs
# the unit tier; tests/check_tiers.py (a unit test) checks the whole list.
#   unit         a library, or the DDS-free logic of a process, tested alone
#                (no DDS participant); seconds each
#   closed-loop  flight libraries flown against the simulator's models in one
#                process (no DDS); up to a minute each
#   integration  the real processes over real Fast DDS
#   scenario     whole missions flown by mcq_scenario (tests/scenarios)
#   compile      builds that must succeed or must be refused by the compiler
#   fuzz         a fuzz target on its seed corpus and fixed mutations of it
#                (tests/fuzz; ./mcq fuzz fuzzes for real)
set(MCQ_TEST_TIERS unit closed-loop integration scenario compile fuzz)
string(REPLACE ";" "|" MCQ_TEST_TIERS_REGEX "${MCQ_TEST_TIERS}")

# mcq_test(NAME SOURCES ... LIBS ... LABELS tier [label ...] [TIMEOUT s])
function(mcq_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  set(tiers ${A_LABELS})
  list(FILTER tiers INCLUDE REGEX "^(${MCQ_TEST_TIERS_REGEX})$")
  list(LENGTH tiers n_tiers)
  if(NOT n_tiers EQUAL 1)
    message(FATAL_ERROR "mcq_test(${name}): LABELS must hold exactly one tier of ${MCQ_TEST_TIERS} (has: ${A_LABELS})")
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${MCQ_WARNINGS})
  target_compile_definitions(${name} PRIVATE MCQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MCQ_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}."
    PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS ${tiers})
  # gtest_discover_tests passes one value per property: the other labels are
  # set once the discovered tests (${name}_TESTS) are known.
  list(LENGTH A_LABELS n_labels)
  if(n_labels GREATER 1)
    set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${script} "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${A_LABELS}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
  endif()
endfunction()

# mcq_bench(NAME SOURCES ... LIBS ...): a Google Benchmark program, run by ./mcq bench.
function(mcq_bench name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${MCQ_WARNINGS})
  target_compile_definitions(${name} PRIVATE MCQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_property(GLOBAL APPEND PROPERTY MCQ_BENCHMARKS ${name})
endfunction()

# mcq_components(dir ...): add_subdirectory for each component folder.
# -DMCQ_ONLY="simulator/dynamics;idl" restricts a build tree to some
# components (handy while a component is being written); empty = all.
set(MCQ_ONLY "" CACHE STRING "Build only these component folders (empty: all)")
function(mcq_components)
  file(RELATIVE_PATH here ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(dir ${ARGN})
    if(here STREQUAL "")
      set(path ${dir})
    else()
      set(path ${here}/${dir})
    endif()
    if(MCQ_ONLY STREQUAL "" OR path IN_LIST MCQ_ONLY)
      add_subdirectory(${dir})
    endif()
  endforeach()
endfunction()

# Binaries in build/bin, next to build/share/mcq (the QoS profiles).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
