# tools/grasp_training: the losses against their exact forms, the trainer's determinism and resume,
# and agdds_train_grasp_model as a process, on small synthetic shards written by the test.
agdds_unit_test(NAME test_grasp_training
  SOURCES test_grasp_training.cpp
  LIBS agdds_grasp_training
  TIMEOUT 300)
target_compile_definitions(test_grasp_training PRIVATE AGDDS_BIN_TRAIN_GRASP_MODEL="$<TARGET_FILE:agdds_train_grasp_model>")
add_dependencies(test_grasp_training agdds_train_grasp_model)
