# The arm_sim service: ArmWorld (scene + arm + camera, no DDS), its DDS adapter, and the main.
add_library(agdds_arm_world arm_world.cpp)
target_include_directories(agdds_arm_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_arm_world PUBLIC agdds_arm_sim agdds_robot agdds_expected)

add_library(agdds_arm_sim_dds arm_sim_adapter.cpp)
target_link_libraries(agdds_arm_sim_dds PUBLIC agdds_arm_world agdds_dds agdds_msg_convert
                                        PRIVATE nlohmann_json::nlohmann_json)

add_executable(arm_sim_service arm_sim_main.cpp)
target_link_libraries(arm_sim_service PRIVATE agdds_arm_sim_dds)
