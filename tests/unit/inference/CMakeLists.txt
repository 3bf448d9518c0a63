agdds_unit_test(NAME test_inference
  SOURCES test_probability_head.cpp test_scene_point_index.cpp test_grasp_energy_gradients.cpp
          test_grasp_energy_batch.cpp test_grasp_energy_allocation.cpp test_grasp_model_file.cpp
          test_langevin.cpp test_grasp_entropy.cpp test_map_point_set.cpp test_finger_sweep.cpp
  LIBS agdds_inference agdds_test_allocation_counter)
