# Times the RGB-D renderer (and scene settling) of arm_sim on one core.
add_executable(arm_sim_bench arm_sim_bench.cpp)
target_link_libraries(arm_sim_bench PRIVATE agdds_arm_sim CLI11::CLI11)
