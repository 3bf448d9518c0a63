# inference: the grasp model side of the method (docs/method.md, grasp model and grasp entropy).
# Algorithm library only (no DDS): the scene points the model sees, their neighbour index, the
# energy model with exact gradients (pose, points, parameters), its weights file, annealed Langevin
# sampling on SE(3) and the grasp entropy with its gradient over the points.
add_library(agdds_inference
  src/scene_point_index.cpp
  src/grasp_probability_head.cpp
  src/grasp_energy_model.cpp
  src/grasp_model_file.cpp
  src/langevin.cpp
  src/grasp_sampling.cpp
  src/grasp_entropy.cpp)
target_include_directories(agdds_inference PUBLIC include PRIVATE src)
target_link_libraries(agdds_inference PUBLIC agdds_grasp agdds_splat Eigen3::Eigen
                                      PRIVATE nlohmann_json::nlohmann_json)
