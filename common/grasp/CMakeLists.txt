# The SE(3) grasp toolkit shared by arm_sim, inference and view selection: grasp coordinates
# (scaled log/exp, the sampler's tangent step), noise on SE(3), the gripper frame and its query
# points. Pure Eigen, on top of common/geometry.
add_library(agdds_grasp
  src/grasp_coordinates.cpp
  src/se3_noise.cpp
  src/gripper.cpp)
target_include_directories(agdds_grasp PUBLIC include)
target_link_libraries(agdds_grasp PUBLIC agdds_geometry Eigen3::Eigen)
