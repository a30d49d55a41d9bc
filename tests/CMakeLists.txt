# Unit tests mirror the source tree; integration/ and scenarios/ run the
# real processes over Fast DDS; bench/ holds the Google Benchmark programs.
foreach(dir simulator/dynamics simulator/world simulator/sensors
            flight/mission flight/control flight/mapping flight/explorer flight/planner
            ground/plan ground/report integration scenarios bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
