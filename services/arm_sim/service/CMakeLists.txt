# The arm_sim service: the DDS adapter around an ArmWorld, and the main.
add_library(agdds_arm_sim_dds arm_sim_adapter.cpp)
target_include_directories(agdds_arm_sim_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_arm_sim_dds PUBLIC agdds_arm_world agdds_dds agdds_msg_convert
                                        PRIVATE nlohmann_json::nlohmann_json)

add_executable(arm_sim_service arm_sim_main.cpp)
target_link_libraries(arm_sim_service PRIVATE agdds_arm_sim_dds)
