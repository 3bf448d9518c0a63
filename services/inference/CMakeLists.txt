# inference: the grasp model side of the method (docs/method.md, grasp model and grasp entropy).
# Algorithm library only (no DDS): the scene points the model sees (extracted from a GaussianMap
# with PCL), their neighbour index, the energy model with exact gradients (pose, points,
# parameters), its weights file, annealed Langevin sampling on SE(3) and the grasp entropy with
# its gradient over the points.
# PCL (Debian's libpcl-dev) by its headers and libraries: its CMake config drags in VTK, whose
# targets need MPI's, none of which the point-cloud modules used here need.
find_path(AGDDS_PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 REQUIRED)
set(AGDDS_PCL_LIBRARIES)
foreach(module common kdtree search octree filters segmentation)
  find_library(AGDDS_PCL_${module} pcl_${module} REQUIRED)
  list(APPEND AGDDS_PCL_LIBRARIES ${AGDDS_PCL_${module}})
endforeach()

add_library(agdds_inference
  src/map_point_set.cpp
  src/scene_point_index.cpp
  src/grasp_probability_head.cpp
  src/grasp_energy_model.cpp
  src/grasp_model_file.cpp
  src/langevin.cpp
  src/grasp_sampling.cpp
  src/grasp_entropy.cpp
  src/grasp_inference.cpp)
target_include_directories(agdds_inference PUBLIC include PRIVATE src)
target_include_directories(agdds_inference SYSTEM PRIVATE ${AGDDS_PCL_INCLUDE_DIR})
target_link_libraries(agdds_inference PUBLIC agdds_grasp agdds_splat agdds_expected Eigen3::Eigen
                                      PRIVATE nlohmann_json::nlohmann_json ${AGDDS_PCL_LIBRARIES})

# The DDS service (adapter + main).
add_subdirectory(service)
