# agdds_label_grasps: ground-truth grasp labels of a seeded arm_sim scene (sampled antipodal
# candidates, each executed as a floating-gripper trial and checked for execution by the arm),
# JSON Lines, resumable.
add_executable(agdds_label_grasps grasp_labels.cpp)
target_link_libraries(agdds_label_grasps PRIVATE agdds_arm_sim agdds_arm_world agdds_image_io agdds_cli nlohmann_json::nlohmann_json)
