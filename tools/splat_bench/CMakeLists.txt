# Speed benchmark of the CPU splatting renderer (forward + backward, Fisher) and of the whole mapping
# training step. Prints markdown.
add_executable(splat_bench splat_bench.cpp)
target_link_libraries(splat_bench PRIVATE agdds_splat agdds_mapping agdds_cli)
