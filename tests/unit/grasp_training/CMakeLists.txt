# tools/grasp_training: the losses against their exact forms, the trainer's determinism and resume,
# agdds_train_grasp_model as a process, on small synthetic shards written by the test; the p_S
# calibration fit and agdds_calibrate_grasp_model.
agdds_unit_test(NAME test_grasp_training
  SOURCES test_grasp_training.cpp
  LIBS agdds_grasp_training
  TIMEOUT 300)
target_compile_definitions(test_grasp_training PRIVATE AGDDS_BIN_TRAIN_GRASP_MODEL="$<TARGET_FILE:agdds_train_grasp_model>"
                                                     AGDDS_BIN_CALIBRATE_GRASP_MODEL="$<TARGET_FILE:agdds_calibrate_grasp_model>")
add_dependencies(test_grasp_training agdds_train_grasp_model agdds_calibrate_grasp_model)
