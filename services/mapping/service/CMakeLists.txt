# The mapping service: RgbdFrame -> TrainingFrame conversion (no DDS), the DDS adapter around a
# MappingSession per episode, and the main.
add_library(agdds_mapping_frames frame_conversion.cpp)
target_include_directories(agdds_mapping_frames PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_mapping_frames PUBLIC agdds_mapping agdds_msgs agdds_msg_convert)

add_library(agdds_map_pictures map_pictures.cpp)
target_include_directories(agdds_map_pictures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_map_pictures PUBLIC agdds_mapping agdds_image_io)

add_library(agdds_mapping_dds mapping_adapter.cpp)
target_link_libraries(agdds_mapping_dds PUBLIC agdds_mapping_frames agdds_map_pictures agdds_dds
                                        PRIVATE nlohmann_json::nlohmann_json)

add_executable(mapping_service mapping_main.cpp)
target_link_libraries(mapping_service PRIVATE agdds_mapping_dds)
