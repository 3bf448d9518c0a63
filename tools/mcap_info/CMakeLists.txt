# agdds_mcap_info: summary of an MCAP recording (like `ros2 bag info`).
add_executable(agdds_mcap_info agdds_mcap_info.cpp recording_summary.cpp)
target_include_directories(agdds_mcap_info PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_mcap_info PRIVATE agdds_mcap)
