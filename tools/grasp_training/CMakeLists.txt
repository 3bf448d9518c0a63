# agdds_train_grasp_model: trains the grasp energy model on the grasp dataset's shards (dual
# denoising score matching in the finite-difference form, dual AP loss, learned temperature, Adam)
# and writes the model library's weights file. agdds_grasp_training is its library (tests link it).
# agdds_calibrate_grasp_model fits the p_S readout to executed samples (below).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(agdds_grasp_training grasp_training_data.cpp average_precision.cpp grasp_training.cpp loss_curve_png.cpp
                                probability_calibration.cpp)
target_include_directories(agdds_grasp_training PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(agdds_grasp_training SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(agdds_grasp_training PUBLIC agdds_inference agdds_grasp_dataset_io agdds_splat nlohmann_json::nlohmann_json
                                           PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

add_executable(agdds_train_grasp_model agdds_train_grasp_model.cpp)
target_link_libraries(agdds_train_grasp_model PRIVATE agdds_grasp_training agdds_cli)

# agdds_calibrate_grasp_model: Platt scaling of p_S on the model's own executed samples.
add_executable(agdds_calibrate_grasp_model agdds_calibrate_grasp_model.cpp)
target_link_libraries(agdds_calibrate_grasp_model PRIVATE agdds_grasp_training agdds_grasp_eval agdds_cli)
