# tools/grasp_eval: the metrics, the stored-map conversion, and the tools as processes.
agdds_unit_test(NAME test_grasp_eval
  SOURCES test_grasp_eval.cpp
  LIBS agdds_grasp_eval agdds_grasp_dataset_scene agdds_inference
  TIMEOUT 120)
target_compile_definitions(test_grasp_eval PRIVATE AGDDS_BIN_EVAL_GRASP_MODEL="$<TARGET_FILE:agdds_eval_grasp_model>"
                                                   AGDDS_BIN_GRASP_PICTURES="$<TARGET_FILE:agdds_grasp_pictures>"
                                                   AGDDS_BIN_LABEL_RESOLUTION="$<TARGET_FILE:agdds_label_resolution>")
add_dependencies(test_grasp_eval agdds_eval_grasp_model agdds_grasp_pictures agdds_label_resolution)
