# Speed benchmark of the CPU splatting renderer (forward + backward, Fisher). Prints markdown.
add_executable(splat_bench splat_bench.cpp)
target_link_libraries(splat_bench PRIVATE agdds_splat CLI11::CLI11)
