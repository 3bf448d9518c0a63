# The benchmark (docs/results.md): run-benchmark.sh runs seeded episodes per policy through the
# launcher (resumable, shardable by seed range); agdds_benchmark_report turns the episode lines
# into the seed's Table 4 / Table 6 rows, paired comparisons and plots.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(agdds_benchmark_stats benchmark_stats.cpp)
target_include_directories(agdds_benchmark_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_benchmark_stats PUBLIC nlohmann_json::nlohmann_json PRIVATE agdds_grasp_eval agdds_grasp_dataset_io)

add_executable(agdds_benchmark_report agdds_benchmark_report.cpp)
target_include_directories(agdds_benchmark_report PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(agdds_benchmark_report PRIVATE agdds_benchmark_stats agdds_grasp_eval agdds_image_io agdds_cli
                                             opencv_core opencv_imgproc)
