# Quality of the mapping service's training on arm_sim pile scenes (held-out PSNR, depth MAE,
# target IoU after 2 and 4 views). Prints markdown, writes JSON and PNGs.
add_executable(agdds_map_bench map_bench.cpp)
target_link_libraries(agdds_map_bench PRIVATE agdds_mapping agdds_arm_sim agdds_frames agdds_msg_convert agdds_views
                                      agdds_image_io agdds_cli nlohmann_json::nlohmann_json)
