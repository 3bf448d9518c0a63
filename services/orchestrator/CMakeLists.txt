# The orchestrator: runs active-grasp episodes against the services over DDS and reports them.
add_executable(orchestrator orchestrator_main.cpp episode_runner.cpp)
target_link_libraries(orchestrator PRIVATE agdds_views agdds_dds agdds_msg_convert agdds_image_io
                                   agdds_frames agdds_splat
                                   nlohmann_json::nlohmann_json)
