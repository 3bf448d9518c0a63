# The mapping service: the DDS adapter around a MappingSession per episode, and the main. Frame
# conversion and map pictures are shared with other services and tools: common/msg_convert,
# common/frames.
add_library(agdds_mapping_dds mapping_adapter.cpp)
target_include_directories(agdds_mapping_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_mapping_dds PUBLIC agdds_mapping agdds_frames agdds_msg_convert agdds_dds
                                        PRIVATE nlohmann_json::nlohmann_json)

add_executable(mapping_service mapping_main.cpp)
target_link_libraries(mapping_service PRIVATE agdds_mapping_dds)
