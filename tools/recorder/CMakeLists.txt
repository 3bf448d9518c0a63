# agdds_record: records catalogue topics type-agnostically (serialized CDR as it arrives) into MCAP.

# The IDL text of every file, compiled in so a recording carries its schemas wherever the binary runs.
file(GLOB idl_files ${AGDDS_IDL_SOURCE_DIR}/*.idl)
list(SORT idl_files)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl_files})
set(idl_table "")
foreach(f IN LISTS idl_files)
  get_filename_component(n ${f} NAME)
  file(READ ${f} text)
  string(APPEND idl_table "    {\"${n}\", R\"agdds_idl(${text})agdds_idl\"},\n")
endforeach()
configure_file(idl_files.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_files.cpp @ONLY)

# Shared with agdds_play (tools/player): the opaque type-name-only TopicDataType and the
# include/exclude topic globs, so recorder and player select topics and carry CDR the same way.
add_library(agdds_dds_opaque STATIC opaque_type.cpp topic_filter.cpp)
target_include_directories(agdds_dds_opaque PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_dds_opaque PUBLIC agdds_dds)

add_executable(agdds_record
  agdds_record.cpp
  idl_schema.cpp
  output_lock.cpp
  topic_recorder.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/idl_files.cpp)
target_include_directories(agdds_record PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_record PRIVATE agdds_dds_opaque agdds_dds agdds_mcap)
