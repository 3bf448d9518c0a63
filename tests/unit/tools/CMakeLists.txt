# The command-line tools as processes: output folders created (or a clear failure), options that
# need another option refused, --help saying what a default does.
agdds_unit_test(NAME test_tool_options
  SOURCES test_tool_options.cpp
  LIBS agdds_splat
  TIMEOUT 240)
target_compile_definitions(test_tool_options PRIVATE
  AGDDS_BIN_SCENE_PICTURES="$<TARGET_FILE:scene_pictures>"
  AGDDS_BIN_MAP_RENDER="$<TARGET_FILE:agdds_map_render>"
  AGDDS_BIN_LABEL_GRASPS="$<TARGET_FILE:agdds_label_grasps>"
  AGDDS_BIN_STATUS="$<TARGET_FILE:agdds_status>"
  AGDDS_BIN_RECORD="$<TARGET_FILE:agdds_record>")
add_dependencies(test_tool_options scene_pictures agdds_map_render agdds_label_grasps agdds_status agdds_record)
