# CPU 3D Gaussian splatting: forward render, exact backward and the Fisher diagonal over means.
# Shared by mapping (training) and view selection (information gain). Pure Eigen + std::thread.
add_library(agdds_splat
  src/gaussian_map.cpp
  src/thread_pool.cpp
  src/projection.cpp
  src/tile_binning.cpp
  src/rasterization.cpp
  src/fisher_diagonal.cpp
  src/splat_renderer.cpp
  src/ply_io.cpp)
target_include_directories(agdds_splat PUBLIC include PRIVATE src)
# The compositing loops use GCC/Clang vector extensions (src/lanes.hpp); no extra flags needed.
target_link_libraries(agdds_splat PUBLIC agdds_camera agdds_geometry Eigen3::Eigen Threads::Threads)
