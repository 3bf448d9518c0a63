# agdds_speed_probe: how fast this machine is right now, for the figures in docs/ (a fixed compute
# workload timed on one and on two threads, relative to the project machine on a quiet day).
add_executable(agdds_speed_probe speed_probe.cpp)
target_link_libraries(agdds_speed_probe PRIVATE Eigen3::Eigen agdds_cli Threads::Threads)
