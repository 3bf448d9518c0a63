# agdds_grasp_dataset: the grasp model's training data (scenes, maps after 2-5 views, labelled
# grasps) as zstd-framed JSON shards. agdds_grasp_dataset_io reads and writes them and turns a
# stored map into the model's ScenePoints (training, evaluation); agdds_grasp_dataset_scene makes
# one scene's record from its seed (this tool, and the evaluation's extra held-out seeds).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD_DATASET REQUIRED IMPORTED_TARGET libzstd)
add_library(agdds_grasp_dataset_io grasp_dataset_io.cpp)
target_include_directories(agdds_grasp_dataset_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_grasp_dataset_io PUBLIC agdds_splat agdds_geometry agdds_inference nlohmann_json::nlohmann_json
                                             Eigen3::Eigen PRIVATE agdds_base64 PkgConfig::ZSTD_DATASET)

add_library(agdds_grasp_dataset_scene grasp_dataset_scene.cpp)
target_include_directories(agdds_grasp_dataset_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_grasp_dataset_scene PUBLIC agdds_grasp_dataset_io agdds_arm_sim agdds_arm_world
                                                PRIVATE agdds_msg_convert agdds_mapping agdds_views)

add_executable(agdds_grasp_dataset agdds_grasp_dataset.cpp)
target_link_libraries(agdds_grasp_dataset PRIVATE agdds_grasp_dataset_scene agdds_cli)
