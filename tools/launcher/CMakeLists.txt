# agdds_launch: starts the services of a launch spec (deploy/launch/*.yaml) as separate processes,
# waits until each is READY, runs the job, and stops everything cleanly.
add_library(agdds_launch_spec launch_spec.cpp)
target_include_directories(agdds_launch_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_launch_spec PUBLIC yaml-cpp)
add_executable(agdds_launch launcher_main.cpp)
target_link_libraries(agdds_launch PRIVATE agdds_launch_spec agdds_dds agdds_process)
target_compile_definitions(agdds_launch PRIVATE AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
