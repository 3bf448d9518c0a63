# mapping_service as a real process, fed with arm_sim-rendered frames of a seeded scene by the test.
agdds_contract_test(NAME contract_mapping SOURCES test_mapping.cpp
                    LIBS agdds_mapping_frames agdds_arm_sim_dds agdds_episode_views
                    SERVICES mapping_service TIMEOUT 300)
