# The DDS interfaces: IDL compiled by fastddsgen at build time, the QoS
# profiles, and the small DDS layer (participant, typed readers/writers)
# that every process's app/ uses. Algorithm libraries never link this.
# dictionary/: the mission dictionary (no DDS), the bottom library of every process.
add_subdirectory(dictionary)

# tool/: what every mcq program shares as a tool: --version (the version and
# the source commit, written at every build by cmake/WriteVersionInfo.cmake),
# --help, and the exit-code convention (tool/exit_codes.hpp).
set(MCQ_VERSION_INFO ${PROJECT_BINARY_DIR}/generated/version_info.cpp)
add_custom_target(mcq_version_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${MCQ_VERSION_INFO}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersionInfo.cmake
  BYPRODUCTS ${MCQ_VERSION_INFO}
  COMMENT "version and source commit"
  VERBATIM)
add_library(mcq_tool STATIC tool/cli.cpp ${MCQ_VERSION_INFO})
add_dependencies(mcq_tool mcq_version_info)
target_include_directories(mcq_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcq_tool PUBLIC CLI11::CLI11)
target_compile_options(mcq_tool PRIVATE ${MCQ_WARNINGS})

mcq_idl_library(mcq_msgs IDLS
  mcq_common.idl mcq_sim.idl mcq_vehicle.idl mcq_lidar.idl mcq_mission.idl mcq_view.idl)

# The IDL text of every message file, includes inlined (the MCAP schemas of
# the mission log, docs/mcap.md), written at build time from the .idl files.
set(MCQ_IDL_FILES mcq_common.idl mcq_sim.idl mcq_vehicle.idl mcq_lidar.idl mcq_mission.idl mcq_view.idl)
set(MCQ_IDL_SCHEMAS ${PROJECT_BINARY_DIR}/generated/idl_schemas.cpp)
set(idl_inputs)
foreach(idl ${MCQ_IDL_FILES})
  list(APPEND idl_inputs ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
endforeach()
string(REPLACE ";" "," idl_list "${MCQ_IDL_FILES}")
add_custom_command(OUTPUT ${MCQ_IDL_SCHEMAS}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${MCQ_IDL_SCHEMAS}
          -DIDLS=${idl_list} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedIdl.cmake
  DEPENDS ${idl_inputs} ${PROJECT_SOURCE_DIR}/cmake/EmbedIdl.cmake
  COMMENT "IDL text of the MCAP schemas" VERBATIM)
add_library(mcq_idl_schemas STATIC ${MCQ_IDL_SCHEMAS})
target_include_directories(mcq_idl_schemas PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(mcq_idl_schemas PRIVATE ${MCQ_WARNINGS})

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
target_link_libraries(mcq_topology_table PRIVATE mcq_dds mcq_tool)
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
