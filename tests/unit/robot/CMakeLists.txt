agdds_unit_test(NAME test_robot
  SOURCES test_robot_description.cpp test_robot_model.cpp test_inverse_kinematics.cpp test_triangle_mesh.cpp test_joint_trajectory.cpp test_collision_check.cpp test_camera_reach.cpp
  LIBS agdds_robot agdds_views)
target_compile_definitions(test_robot PRIVATE
  AGDDS_ARM_URDF="${PROJECT_SOURCE_DIR}/services/arm_sim/models/panda_like.urdf")
