# The orchestrator: runs active-grasp episodes against the services over DDS and reports them.
add_library(agdds_episode_views episode_views.cpp)
target_include_directories(agdds_episode_views PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_episode_views PUBLIC agdds_geometry)

add_executable(orchestrator orchestrator_main.cpp episode_runner.cpp)
target_link_libraries(orchestrator PRIVATE agdds_episode_views agdds_dds agdds_msg_convert agdds_image_io
                                   agdds_mapping_frames agdds_map_pictures
                                   nlohmann_json::nlohmann_json)
