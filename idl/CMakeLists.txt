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

set(generated_sources)
foreach(name IN LISTS AGDDS_IDL_FILES)
  set(outputs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx)
  if(NOT name STREQUAL "topics")  # constants only: no PubSubTypes are generated
    list(APPEND outputs ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  endif()
  # -cs: IDL identifiers are case-insensitive by default, which rejects `Header header;`.
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN} -cs -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${all_idl}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(FILTER outputs INCLUDE REGEX "\\.cxx$")
  list(APPEND generated_sources ${outputs})
endforeach()

add_library(agdds_msgs STATIC ${generated_sources})
# Generated code is not ours to lint; it includes its siblings by bare name.
target_compile_options(agdds_msgs PRIVATE -w)
target_include_directories(agdds_msgs PUBLIC ${AGDDS_IDL_GEN_ROOT} ${gen_dir})
target_link_libraries(agdds_msgs PUBLIC fastrtps fastcdr)

# The IDL text of every file, for tools that store schemas (the recorder writes it into MCAP).
set(AGDDS_IDL_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "Folder of the project's IDL files")
