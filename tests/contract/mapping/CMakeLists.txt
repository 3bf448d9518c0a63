# mapping_service as a real process, fed with arm_sim-rendered frames of a seeded scene by the test.
agdds_contract_test(NAME contract_mapping SOURCES test_mapping.cpp
                    LIBS agdds_mapping agdds_arm_sim agdds_msg_convert agdds_views
                    SERVICES mapping_service TIMEOUT 300)
# Issue 5's proof of use: record a live arm_sim + mapping episode, replay it into a fresh mapping
# service, get the same map.
agdds_contract_test(NAME contract_replay_mapping SOURCES test_replay_mapping.cpp
                    LIBS agdds_msg_convert agdds_views agdds_service_clients agdds_mcap
                    SERVICES arm_sim_service mapping_service agdds_record agdds_play TIMEOUT 300)
