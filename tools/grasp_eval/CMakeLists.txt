# Evaluation and pictures of the grasp model (docs/grasp_model.md, Evaluation):
# agdds_eval_grasp_model (Table 5 figures on held-out dataset scenes) and agdds_grasp_pictures
# (sampled grasps drawn as grippers coloured by p_S). agdds_grasp_eval: the metrics and drawing
# (OpenCV stays inside grasp_drawing.cpp).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(agdds_grasp_eval grasp_eval_metrics.cpp grasp_drawing.cpp)
target_include_directories(agdds_grasp_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(agdds_grasp_eval PUBLIC agdds_geometry agdds_grasp agdds_camera agdds_image_io
                                       PRIVATE opencv_core opencv_imgproc)

add_executable(agdds_eval_grasp_model agdds_eval_grasp_model.cpp)
target_link_libraries(agdds_eval_grasp_model PRIVATE agdds_grasp_eval agdds_grasp_dataset_scene agdds_inference CLI11::CLI11)

add_executable(agdds_grasp_pictures agdds_grasp_pictures.cpp)
target_link_libraries(agdds_grasp_pictures PRIVATE agdds_grasp_eval agdds_grasp_dataset_scene agdds_inference agdds_splat CLI11::CLI11)
