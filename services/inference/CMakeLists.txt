# inference: the grasp model (docs/method.md, grasp model). Algorithm library only (no DDS).
# PCL (Debian's libpcl-dev) by its headers and libraries: its CMake config drags in VTK, whose
# targets need MPI's, none of which the point-cloud modules used here need.
find_path(AGDDS_PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 REQUIRED)
set(AGDDS_PCL_LIBRARIES)
foreach(module common kdtree search octree filters segmentation)
  find_library(AGDDS_PCL_${module} pcl_${module} REQUIRED)
  list(APPEND AGDDS_PCL_LIBRARIES ${AGDDS_PCL_${module}})
endforeach()

add_library(agdds_inference src/map_point_set.cpp)
target_include_directories(agdds_inference PUBLIC include PRIVATE src)
target_include_directories(agdds_inference SYSTEM PRIVATE ${AGDDS_PCL_INCLUDE_DIR})
target_link_libraries(agdds_inference PUBLIC agdds_splat Eigen3::Eigen PRIVATE ${AGDDS_PCL_LIBRARIES})
