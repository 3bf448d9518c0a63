# DDS transport benchmark between two processes (not a test): latency and throughput of
# RGB-D-sized samples with the project's profile.
add_executable(dds_bench dds_bench.cpp)
target_link_libraries(dds_bench PRIVATE agdds_dds agdds_process)
