# Typed clients of every service, one class per service: the one way a program of ours (the
# orchestrator, the contract tests, tools) calls a service over DDS and gets its reply or a
# Failure naming the service and why.
add_library(agdds_service_clients src/service_clients.cpp)
target_include_directories(agdds_service_clients PUBLIC include)
target_link_libraries(agdds_service_clients PUBLIC agdds_dds agdds_msg_convert agdds_expected)
