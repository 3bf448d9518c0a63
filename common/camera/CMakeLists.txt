# The pinhole camera model, once for the whole project (renderer, splatting, views, mapping).
add_library(agdds_camera src/pinhole_camera.cpp)
target_include_directories(agdds_camera PUBLIC include)
target_link_libraries(agdds_camera PUBLIC agdds_geometry)
