# Robot models: URDF (urdfdom) -> description -> Simbody multibody system, kinematics and IK.
# Simbody and urdfdom stay private: only simbody_robot.hpp exposes Simbody, for simulators.
find_package(Simbody REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)

add_library(agdds_robot
  src/robot_description.cpp
  src/triangle_mesh.cpp
  src/simbody_robot.cpp
  src/robot_model.cpp
  src/inverse_kinematics.cpp
  src/joint_trajectory.cpp
  src/collision_check.cpp
  src/camera_reach.cpp)
target_include_directories(agdds_robot PUBLIC include)
target_link_libraries(agdds_robot PUBLIC agdds_geometry Eigen3::Eigen)
# Simbody's headers are needed by users of simbody_robot.hpp only; the include path is public so
# that those (arm_sim) can use it, the libraries are linked here once.
target_link_libraries(agdds_robot PUBLIC ${Simbody_LIBRARIES})
# Debian's Simbody 3.7 is built without NDEBUG and some of its classes (StateImpl's cache entries)
# change layout with NDEBUG: a Release TU that includes Simbody.h crashes inside realizeTopology.
# Every source that includes Simbody must therefore undo NDEBUG (simbody_robot.hpp checks this).
set(AGDDS_SIMBODY_COMPILE_OPTIONS -UNDEBUG CACHE INTERNAL "compile options for sources that include Simbody.h")
set_source_files_properties(src/simbody_robot.cpp src/robot_model.cpp PROPERTIES COMPILE_OPTIONS "${AGDDS_SIMBODY_COMPILE_OPTIONS}")
target_include_directories(agdds_robot PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(agdds_robot PRIVATE ${urdfdom_LIBRARIES})
