agdds_unit_test(NAME test_arm_sim
  SOURCES test_object_library.cpp test_scene_generation.cpp test_rgbd_renderer.cpp test_grasp_trial.cpp
  LIBS agdds_arm_sim
  TIMEOUT 120)
