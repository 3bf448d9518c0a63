# Child processes: start a binary with arguments and environment, stop it, always reap it.
# Used by the launcher, the contract-test harness and the benchmarks.
add_library(agdds_process src/child_process.cpp)
target_include_directories(agdds_process PUBLIC include)
