# tools/grasp_dataset: the shard format, and the tool as a process.
agdds_unit_test(NAME test_grasp_dataset
  SOURCES test_grasp_dataset.cpp
  LIBS agdds_grasp_dataset_io
  TIMEOUT 300)
target_compile_definitions(test_grasp_dataset PRIVATE AGDDS_BIN_GRASP_DATASET="$<TARGET_FILE:agdds_grasp_dataset>")
add_dependencies(test_grasp_dataset agdds_grasp_dataset)
