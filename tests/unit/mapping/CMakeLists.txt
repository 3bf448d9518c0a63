agdds_unit_test(NAME test_mapping
  SOURCES test_training_loss.cpp test_adam.cpp test_voxel_hash.cpp test_rgbd_initialization.cpp
          test_allocation_free.cpp test_map_trainer.cpp test_mapping_session.cpp
  LIBS agdds_mapping agdds_test_allocation_counter
  TIMEOUT 120)
