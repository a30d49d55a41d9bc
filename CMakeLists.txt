cmake_minimum_required(VERSION 3.25)
project(mcq VERSION 0.1.0 LANGUAGES CXX)

# Mars Coaxial Quadrotor: flight stack, ground station and simulator.
# Libraries (pure C++, no DDS) live in each process's component folders;
# each process has a thin DDS layer in its app/ folder.
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(McqOptions)
include(McqDependencies)
include(McqIdl)
include(McqLayering)

enable_testing()

mcq_components(idl)
add_subdirectory(simulator)
add_subdirectory(flight)
add_subdirectory(ground)
add_subdirectory(tests)

# Who links whom, for the layering test (tests/check_layering.py).
mcq_write_link_graph(${PROJECT_BINARY_DIR}/link-graph.txt)

# ./mcq bench runs every program registered with mcq_bench().
get_property(_benches GLOBAL PROPERTY MCQ_BENCHMARKS)
string(REPLACE ";" "\n" _benches_lines "${_benches}")
file(WRITE ${PROJECT_BINARY_DIR}/benchmarks.txt "${_benches_lines}\n")
