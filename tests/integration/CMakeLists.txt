# Integration tests: the real processes over real Fast DDS.
foreach(dir cyclone dds sim ground flight slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
