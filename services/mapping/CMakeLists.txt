# mapping: the training side of the method (method.md section 1). Algorithm library only (no DDS):
# observed frames, the reference loss with its exact gradient, Adam per parameter group, and the
# RGB-D initialisation of a Gaussian map. The rasterizer itself is common/splat.
add_library(agdds_mapping
  src/ssim.cpp
  src/training_loss.cpp
  src/adam.cpp
  src/voxel_hash.cpp
  src/rgbd_initialization.cpp
  src/map_trainer.cpp
  src/mapping_session.cpp)
target_include_directories(agdds_mapping PUBLIC include PRIVATE src)
target_link_libraries(agdds_mapping PUBLIC agdds_frames agdds_splat agdds_camera agdds_geometry Eigen3::Eigen)
add_subdirectory(service)
