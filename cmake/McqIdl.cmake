# mcq_idl_library(NAME IDLS a.idl b.idl ...)
# Runs fastddsgen on each IDL at build time (outputs in the build tree, never
# committed) and compiles the generated types into one library.
find_program(FASTDDSGEN fastddsgen REQUIRED)

function(mcq_idl_library name)
  cmake_parse_arguments(A "" "" "IDLS" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources)
  foreach(idl ${A_IDLS})
    get_filename_component(base ${idl} NAME_WE)
    set(outs ${out_dir}/${base}.cxx ${out_dir}/${base}.h
             ${out_dir}/${base}PubSubTypes.cxx ${out_dir}/${base}PubSubTypes.h)
    # fastddsgen: -replace or stale outputs are kept; -d must exist first.
    add_custom_command(OUTPUT ${outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND ${FASTDDSGEN} -replace -cs -d ${out_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
              ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
      COMMENT "fastddsgen ${idl}" VERBATIM)
    list(APPEND sources ${out_dir}/${base}.cxx ${out_dir}/${base}PubSubTypes.cxx)
  endforeach()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${out_dir})
  target_link_libraries(${name} PUBLIC fastcdr fastrtps)
endfunction()
