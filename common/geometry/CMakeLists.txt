# SE(3)/SO(3) maths shared by the simulator, view selection and the grasp sampler. Pure Eigen.
add_library(agdds_geometry src/se3.cpp)
target_include_directories(agdds_geometry PUBLIC include)
target_link_libraries(agdds_geometry PUBLIC Eigen3::Eigen)
