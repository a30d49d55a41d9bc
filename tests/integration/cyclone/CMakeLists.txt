# Another vendor without credentials: an Eclipse Cyclone DDS participant with
# the types idlc compiles from our idl/ (C, its own generated headers, so it
# links nothing of the project's Fast DDS layer).
enable_language(C)
find_package(CycloneDDS 0.10 REQUIRED)
idlc_generate(TARGET mcq_cyclone_types
  FILES ${PROJECT_SOURCE_DIR}/idl/mcq_common.idl ${PROJECT_SOURCE_DIR}/idl/mcq_vehicle.idl
        ${PROJECT_SOURCE_DIR}/idl/mcq_mission.idl
  INCLUDES ${PROJECT_SOURCE_DIR}/idl)
add_executable(mcq_cyclone_intruder cyclone_intruder.c)
target_link_libraries(mcq_cyclone_intruder PRIVATE mcq_cyclone_types CycloneDDS::ddsc)
