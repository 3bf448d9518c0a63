# tools/benchmark: the statistics against hand-computed values, and the report tool as a process.
agdds_unit_test(NAME test_benchmark_stats SOURCES test_benchmark_stats.cpp LIBS agdds_benchmark_stats agdds_grasp_dataset_io)
target_compile_definitions(test_benchmark_stats PRIVATE AGDDS_BIN_BENCHMARK_REPORT="$<TARGET_FILE:agdds_benchmark_report>")
add_dependencies(test_benchmark_stats agdds_benchmark_report)
