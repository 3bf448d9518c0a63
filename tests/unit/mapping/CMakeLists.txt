agdds_unit_test(NAME test_mapping
  SOURCES test_training_loss.cpp test_adam.cpp test_voxel_hash.cpp test_rgbd_initialization.cpp
          test_allocation_free.cpp test_map_trainer.cpp test_mapping_session.cpp
  LIBS agdds_mapping agdds_test_allocation_counter
  TIMEOUT 120)

# mapping's DDS adapter in one process: frame acceptance and rejection reasons (fast; the contract
# test runs the same service as a process).
agdds_unit_test(NAME test_mapping_adapter
  SOURCES test_mapping_adapter.cpp
  LIBS agdds_mapping_dds agdds_contract_harness nlohmann_json::nlohmann_json
  TIMEOUT 60)
# The service's own test may include its adapter header (the service folder is PRIVATE to others).
target_include_directories(test_mapping_adapter PRIVATE ${CMAKE_SOURCE_DIR}/services/mapping/service)
