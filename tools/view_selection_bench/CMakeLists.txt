# Speed of the view selection scores (192 candidates, synthetic map) on 1 and 2 threads. Prints markdown.
add_executable(view_selection_bench view_selection_bench.cpp)
target_link_libraries(view_selection_bench PRIVATE agdds_view_selection agdds_cli)
