# CPU 3D Gaussian splatting: forward render, exact backward and the Fisher diagonal over means.
# Shared by mapping (training) and view selection (information gain). Pure Eigen + std::thread.
add_library(agdds_splat
  src/gaussian_map.cpp
  src/thread_pool.cpp
  src/projection.cpp
  src/tile_binning.cpp
  src/rasterization.cpp
  src/rasterization_avx2.cpp
  src/fisher_diagonal.cpp
  src/splat_renderer.cpp
  src/ply_io.cpp)
target_include_directories(agdds_splat PUBLIC include PRIVATE src)
# The compositing loops use GCC/Clang vector extensions (src/lanes.hpp). Their 8-lane AVX2 copy
# (src/rasterization_avx2.cpp) alone is built with -mavx2 and runs only where the CPU has AVX2, so
# the library still runs on any x86-64 (docs/splatting.md). Elsewhere that file builds empty.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx2 AGDDS_HAVE_MAVX2)
if(AGDDS_HAVE_MAVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(src/rasterization_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  target_compile_definitions(agdds_splat PRIVATE AGDDS_SPLAT_AVX2)
endif()
target_link_libraries(agdds_splat PUBLIC agdds_camera agdds_geometry Eigen3::Eigen Threads::Threads)
