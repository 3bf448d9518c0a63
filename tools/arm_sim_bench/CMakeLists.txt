# Times the RGB-D renderer (and scene settling) of arm_sim on one core.
add_executable(arm_sim_bench arm_sim_bench.cpp)
target_link_libraries(arm_sim_bench PRIVATE agdds_arm_sim agdds_cli)

# Floating gripper vs full-arm execution on the same sampled grasps (agreement, rates, real-time factor).
add_executable(agdds_grasp_agreement grasp_agreement.cpp)
target_link_libraries(agdds_grasp_agreement PRIVATE agdds_arm_world agdds_image_io agdds_cli nlohmann_json::nlohmann_json)
