# view_selection: the next-best-view algorithm (the method's view score, docs/view_selection.md).
# Algorithm library (no DDS): candidate views, the reachability filter, H_v of each
# candidate with the shared rasterizer, and the activegrasp / fisherrf / breyer / random / fixed scores.
add_library(agdds_view_selection
  src/tsdf_grid.cpp
  src/view_selector.cpp)
target_include_directories(agdds_view_selection PUBLIC include PRIVATE src)
target_link_libraries(agdds_view_selection PUBLIC agdds_splat agdds_views agdds_camera agdds_geometry Eigen3::Eigen)

# The DDS service (adapter + main).
add_subdirectory(service)
