# arm_sim: the simulated world every other service sees. Algorithm library only (no DDS): robot
# model from URDF, procedural objects, pile/packed scenes settled in Simbody, RGB-D rendering.
find_package(Simbody REQUIRED CONFIG)

add_library(agdds_arm_sim
  src/object_library.cpp
  src/scene.cpp
  src/contact_model.cpp
  src/scene_settling.cpp
  src/arm_control.cpp
  src/arm_motion.cpp
  src/grasp_outcome.cpp
  src/grasp_trial.cpp
  src/trial_system.cpp
  src/grasp_sampling.cpp
  src/grasp_precheck.cpp
  src/scene_generation.cpp
  src/settled_scene_cache.cpp
  src/rgbd_renderer.cpp
  src/scene_rendering.cpp)
target_include_directories(agdds_arm_sim PUBLIC include PRIVATE src)
target_link_libraries(agdds_arm_sim PUBLIC agdds_robot agdds_camera agdds_geometry agdds_frames PRIVATE nlohmann_json::nlohmann_json)
# Sources that include Simbody must not see NDEBUG (see common/robot/CMakeLists.txt).
set_source_files_properties(src/contact_model.cpp src/scene_settling.cpp src/grasp_trial.cpp src/trial_system.cpp src/arm_control.cpp src/arm_motion.cpp PROPERTIES COMPILE_OPTIONS "${AGDDS_SIMBODY_COMPILE_OPTIONS}")
# GCC 12 sees SimTK::Rotation's column writes (SimTKcommon Vec.h) as out of bounds in this file:
# a false positive inside Simbody's header.
set_property(SOURCE src/scene_settling.cpp APPEND PROPERTY COMPILE_OPTIONS -Wno-array-bounds)
# Where binaries find the shipped robot model when run from the build tree.
target_compile_definitions(agdds_arm_sim PUBLIC AGDDS_ARM_SIM_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")

# ArmWorld: the scene, the arm and its camera as the service (and tools) drive them; no DDS.
add_library(agdds_arm_world src/arm_world.cpp)
target_link_libraries(agdds_arm_world PUBLIC agdds_arm_sim agdds_robot agdds_expected)

# The DDS service (adapter + main) built on the library above; it is written separately, so the
# library builds and tests on its own while service/ does not exist yet.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/service/CMakeLists.txt)
  add_subdirectory(service)
endif()
