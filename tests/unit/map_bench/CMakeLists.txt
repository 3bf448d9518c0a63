# agdds_map_bench's target-fidelity metrics against meshes and renders whose answers are known.
agdds_unit_test(NAME test_target_fidelity SOURCES test_target_fidelity.cpp LIBS agdds_map_fidelity agdds_arm_sim)
