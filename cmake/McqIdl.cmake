# mcq_idl_library(NAME IDLS a.idl b.idl ...)
# Runs fastddsgen on the IDL files at build time (outputs in the build tree,
# never committed) and compiles the generated types into one library.
# One custom command for all files, fastddsgen run on one file at a time:
# fastddsgen also regenerates the files an IDL includes, so separate parallel
# runs would race on the same outputs, and one run given several files has
# been seen (on a loaded machine) to leave an included file's header without
# its types (its own threads writing the same file); a run on one file alone
# writes its includes whole.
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
  set(commands)
  foreach(input ${inputs})
    list(APPEND commands COMMAND ${FASTDDSGEN} -replace -cs -d ${out_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${input})
  endforeach()
  add_custom_command(OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    ${commands}
    DEPENDS ${inputs}
    COMMENT "fastddsgen ${A_IDLS}" VERBATIM)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${out_dir})
  target_link_libraries(${name} PUBLIC fastcdr fastrtps)
endfunction()
