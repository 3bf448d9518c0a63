# Grasp evaluation shared by the orchestrator, the benchmark and the grasp model tools: average
# precision, calibration (ECE, reliability bins), pose distances, and pictures (grippers drawn in a
# camera image coloured by p_S, reliability diagrams). OpenCV stays inside grasp_drawing.cpp.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(agdds_grasp_eval src/grasp_eval_metrics.cpp src/grasp_drawing.cpp)
target_include_directories(agdds_grasp_eval PUBLIC include PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(agdds_grasp_eval PUBLIC agdds_geometry agdds_grasp agdds_camera agdds_image_io
                                       PRIVATE opencv_core opencv_imgproc)
