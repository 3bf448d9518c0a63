# IDL contracts, compiled by fastddsgen into the build tree (never into the source tree).
# Consumers include them as "agdds/msg/<file>.h" and "agdds/msg/<file>PubSubTypes.h".
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(AGDDS_IDL_FILES common scene camera map grasp view episode bench topics)
set(AGDDS_IDL_GEN_ROOT ${CMAKE_BINARY_DIR}/generated)
set(gen_dir ${AGDDS_IDL_GEN_ROOT}/agdds/msg)
# fastddsgen refuses to write into a folder that does not exist yet.
file(MAKE_DIRECTORY ${gen_dir})

set(all_idl)
foreach(name IN LISTS AGDDS_IDL_FILES)
  list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()

# One fastddsgen run for every file: each run also parses (and, with -replace, regenerates) the
# files an IDL includes, so two runs in parallel (make -j2) raced on the same included file and one
# read it empty ("grasp.idl:1:0: mismatched input '<EOF>'", a fresh-clone CI build, 2026-12-25).
# One JVM start instead of nine, too.
set(generated_outputs)
set(generated_sources)
foreach(name IN LISTS AGDDS_IDL_FILES)
  list(APPEND generated_outputs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx)
  list(APPEND generated_sources ${gen_dir}/${name}.cxx)
  if(NOT name STREQUAL "topics")  # constants only: no PubSubTypes are generated
    list(APPEND generated_outputs ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
    list(APPEND generated_sources ${gen_dir}/${name}PubSubTypes.cxx)
  endif()
endforeach()
# -cs: IDL identifiers are case-insensitive by default, which rejects `Header header;`.
add_custom_command(
  OUTPUT ${generated_outputs}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${all_idl}
  DEPENDS ${all_idl}
  COMMENT "fastddsgen ${AGDDS_IDL_FILES}"
  VERBATIM)

add_library(agdds_msgs STATIC ${generated_sources})
# Generated code is not ours to lint; it includes its siblings by bare name.
target_compile_options(agdds_msgs PRIVATE -w)
target_include_directories(agdds_msgs PUBLIC ${AGDDS_IDL_GEN_ROOT} ${gen_dir})
target_link_libraries(agdds_msgs PUBLIC fastrtps fastcdr)

# The IDL text of every file, for tools that store schemas (the recorder writes it into MCAP).
set(AGDDS_IDL_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "Folder of the project's IDL files")
