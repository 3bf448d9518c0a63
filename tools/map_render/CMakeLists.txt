# Renders a 3DGS .ply (the mapping service's export, or another tool's) from any camera pose to PNGs.
add_executable(agdds_map_render map_render.cpp)
target_link_libraries(agdds_map_render PRIVATE agdds_splat agdds_image_io agdds_geometry agdds_cli)
