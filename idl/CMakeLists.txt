# The DDS interfaces: IDL compiled by fastddsgen at build time, the QoS
# profiles, and the small DDS layer (participant, typed readers/writers)
# that every process's app/ uses. Algorithm libraries never link this.
# dictionary/: the mission dictionary (no DDS), the bottom library of every process.
add_subdirectory(dictionary)

mcq_idl_library(mcq_msgs IDLS
  mcq_common.idl mcq_sim.idl mcq_vehicle.idl mcq_lidar.idl mcq_mission.idl)

add_library(mcq_dds STATIC dds/node.cpp)
target_include_directories(mcq_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcq_dds PUBLIC mcq_msgs mcq_dictionary fastrtps fastcdr Threads::Threads)
target_compile_definitions(mcq_dds PRIVATE
  MCQ_QOS_SOURCE_FILE="${CMAKE_CURRENT_SOURCE_DIR}/qos/mcq_qos.xml")
target_compile_options(mcq_dds PRIVATE ${MCQ_WARNINGS})

# The binaries find the profiles at <bin>/../share/mcq/mcq_qos.xml.
configure_file(qos/mcq_qos.xml ${PROJECT_BINARY_DIR}/share/mcq/mcq_qos.xml COPYONLY)

# The topic table of docs/interfaces.md, printed from dds/topology.hpp.
add_executable(mcq_topology_table dds/topology_table.cpp)
target_link_libraries(mcq_topology_table PRIVATE mcq_dds)
target_compile_options(mcq_topology_table PRIVATE ${MCQ_WARNINGS})

# DDS-Security: key folder layout and checks, governance and permissions from
# the topology, the key folder maker (openssl tool) and its command mcq_keys.
add_library(mcq_dds_security STATIC security/security.cpp)
target_include_directories(mcq_dds_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcq_dds_security PUBLIC mcq_msgs PRIVATE OpenSSL::Crypto)
target_compile_options(mcq_dds_security PRIVATE ${MCQ_WARNINGS})
target_link_libraries(mcq_dds PUBLIC mcq_dds_security)
add_executable(mcq_keys security/mcq_keys.cpp)
target_link_libraries(mcq_keys PRIVATE mcq_dds_security CLI11::CLI11)
target_compile_options(mcq_keys PRIVATE ${MCQ_WARNINGS})
