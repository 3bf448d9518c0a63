# agdds_mcap_info: summary of an MCAP recording (like `ros2 bag info`) and export of its images
# (PNG, depth in mm as 16-bit PNG, a nerfstudio transforms.json) and maps (3DGS .ply), and the
# conversion of a recording to Foxglove's well-known schemas (JSON). The export
# deserializes RgbdFrame and GaussianMap with the generated types; summary and export are a
# library so tests call them directly too.
add_library(agdds_mcap_inspect STATIC recording_summary.cpp recording_export.cpp foxglove_export.cpp foxglove_schemas.cpp)
target_include_directories(agdds_mcap_inspect PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_mcap_inspect PUBLIC agdds_mcap PRIVATE agdds_dds_opaque agdds_msgs agdds_msg_convert
                      agdds_image_io agdds_splat agdds_base64 Eigen3::Eigen nlohmann_json::nlohmann_json)

add_executable(agdds_mcap_info agdds_mcap_info.cpp)
target_link_libraries(agdds_mcap_info PRIVATE agdds_mcap_inspect agdds_cli)
