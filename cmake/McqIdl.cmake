# mcq_idl_library(NAME IDLS a.idl b.idl ...)
# Runs fastddsgen on the IDL files at build time (outputs in the build tree,
# never committed) and compiles the generated types into one library.
# One invocation for all files: fastddsgen also regenerates the files an IDL
# includes, so separate parallel runs would race on the same outputs.
find_program(FASTDDSGEN fastddsgen REQUIRED)

function(mcq_idl_library name)
  cmake_parse_arguments(A "" "" "IDLS" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources)
  set(outputs)
  set(inputs)
  foreach(idl ${A_IDLS})
    get_filename_component(base ${idl} NAME_WE)
    list(APPEND outputs ${out_dir}/${base}.cxx ${out_dir}/${base}.h
                        ${out_dir}/${base}PubSubTypes.cxx ${out_dir}/${base}PubSubTypes.h)
    list(APPEND sources ${out_dir}/${base}.cxx ${out_dir}/${base}PubSubTypes.cxx)
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  endforeach()
  # -replace: without it stale outputs are silently kept; -d must exist first.
  add_custom_command(OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${FASTDDSGEN} -replace -cs -d ${out_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${inputs}
    DEPENDS ${inputs}
    COMMENT "fastddsgen ${A_IDLS}" VERBATIM)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${out_dir})
  target_link_libraries(${name} PUBLIC fastcdr fastrtps)
endfunction()
