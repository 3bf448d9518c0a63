agdds_unit_test(NAME test_grasp
  SOURCES test_so3_jacobians.cpp test_grasp_coordinates.cpp test_se3_noise.cpp test_gripper.cpp
  LIBS agdds_grasp agdds_robot)
# The gripper test reads the arm's URDF (through agdds_robot's description, no Simbody) to prove
# the gripper constants are the arm_sim hand.
target_compile_definitions(test_grasp PRIVATE
  AGDDS_ARM_URDF="${PROJECT_SOURCE_DIR}/services/arm_sim/models/panda_like.urdf")
