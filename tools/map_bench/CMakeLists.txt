# Quality of the mapping service's training on arm_sim pile scenes (held-out PSNR, depth MAE,
# target IoU after 2 and 4 views; target fidelity against the true mesh after 2, 3 and 4 views).
# Prints markdown, writes JSON and PNGs.
# The fidelity metrics (distances between the target Gaussians and the true mesh), unit-tested.
add_library(agdds_map_fidelity STATIC target_fidelity.cpp)
target_include_directories(agdds_map_fidelity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_map_fidelity PUBLIC agdds_robot agdds_splat agdds_camera agdds_frames agdds_geometry)
add_executable(agdds_map_bench map_bench.cpp)
target_link_libraries(agdds_map_bench PRIVATE agdds_map_fidelity agdds_mapping agdds_arm_sim agdds_frames agdds_msg_convert agdds_views
                                      agdds_image_io agdds_cli nlohmann_json::nlohmann_json)
