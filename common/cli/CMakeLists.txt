# Command lines of every binary: CLI11 behind a small front, compiled once (agdds/cli/cli.hpp says why).
add_library(agdds_cli src/cli.cpp)
target_include_directories(agdds_cli PUBLIC include)
target_link_libraries(agdds_cli PRIVATE CLI11::CLI11)
