# agdds_status: which services are up on a domain, and their lifecycle commands from the shell.
add_executable(agdds_status status_main.cpp)
target_link_libraries(agdds_status PRIVATE agdds_dds)
