agdds_unit_test(NAME test_arm_sim
  SOURCES test_object_library.cpp test_scene_generation.cpp test_rgbd_renderer.cpp test_grasp_trial.cpp test_grasp_sampling.cpp test_grasp_precheck.cpp test_arm_motion.cpp
          test_grasp_outcome.cpp test_grasp_schedule.cpp
  LIBS agdds_arm_sim
  TIMEOUT 120)

# The grasp-labelling CLI run as a process (tools/grasp_labels).
agdds_unit_test(NAME test_label_grasps
  SOURCES test_label_grasps.cpp
  LIBS nlohmann_json::nlohmann_json
  TIMEOUT 120)
target_compile_definitions(test_label_grasps PRIVATE AGDDS_BIN_LABEL_GRASPS="$<TARGET_FILE:agdds_label_grasps>")
add_dependencies(test_label_grasps agdds_label_grasps)

# ArmWorld (the service's world without DDS): moves, path checks, grasp execution.
agdds_unit_test(NAME test_arm_world
  SOURCES test_arm_world.cpp
  LIBS agdds_arm_world
  TIMEOUT 180)

# arm_sim's DDS adapter in one process: request validation and reply statuses (fast; the contract
# test runs the same service as a process).
agdds_unit_test(NAME test_arm_sim_adapter
  SOURCES test_arm_sim_adapter.cpp
  LIBS agdds_arm_sim_dds agdds_contract_harness nlohmann_json::nlohmann_json
  TIMEOUT 120)
# The service's own test may include its adapter header (the service folder is PRIVATE to others).
target_include_directories(test_arm_sim_adapter PRIVATE ${CMAKE_SOURCE_DIR}/services/arm_sim/service)
