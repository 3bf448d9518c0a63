# Camera poses around the target: the episode's fixed views and the candidate-view distribution
# (orchestrator, view selection, grasp dataset). Pure Eigen.
add_library(agdds_views src/candidate_views.cpp)
target_include_directories(agdds_views PUBLIC include)
target_link_libraries(agdds_views PUBLIC agdds_geometry)
