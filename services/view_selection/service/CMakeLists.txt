# The view selection service: the DDS adapter around ViewSelector (with the arm's shared camera
# reachability check, common/robot CameraReach), and the main.
add_library(agdds_view_selection_dds view_selection_adapter.cpp)
target_include_directories(agdds_view_selection_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_view_selection_dds PUBLIC agdds_view_selection agdds_robot agdds_dds agdds_msg_convert
                                               nlohmann_json::nlohmann_json)

add_executable(view_selection_service view_selection_main.cpp)
target_link_libraries(view_selection_service PRIVATE agdds_view_selection_dds)
# The arm is arm_sim's model file (a data file, not arm_sim code).
target_compile_definitions(view_selection_service PRIVATE
  AGDDS_DEFAULT_ARM_URDF="${PROJECT_SOURCE_DIR}/services/arm_sim/models/panda_like.urdf")
