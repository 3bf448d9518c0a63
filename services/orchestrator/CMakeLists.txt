# The orchestrator: runs active-grasp episodes against the services over DDS and reports them.
# agdds_orchestrator: the episode phases (episode_runner), the clients of every service
# (episode_services, over common/service_clients), the report and its pictures; the executable adds the command line.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(agdds_orchestrator episode_services.cpp episode_runner.cpp episode_pictures.cpp episode_report.cpp)
target_include_directories(agdds_orchestrator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(agdds_orchestrator PUBLIC agdds_dds agdds_msg_convert agdds_service_clients nlohmann_json::nlohmann_json
                                         PRIVATE agdds_views agdds_image_io agdds_frames agdds_splat agdds_grasp_eval
                                                 opencv_core opencv_imgproc)
add_executable(orchestrator orchestrator_main.cpp)
target_include_directories(orchestrator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(orchestrator PRIVATE agdds_orchestrator)
