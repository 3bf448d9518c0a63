# Conversions between IDL messages and the maths types (Eigen poses, PinholeCamera, camera frames), and the
# validation every service applies to incoming messages before trusting them.
add_library(agdds_msg_convert src/convert.cpp src/map_convert.cpp src/validate.cpp src/frame_convert.cpp src/map_versions.cpp)
target_include_directories(agdds_msg_convert PUBLIC include)
target_link_libraries(agdds_msg_convert PUBLIC agdds_msgs agdds_geometry agdds_camera agdds_splat agdds_frames agdds_expected)
