# Writes PNGs (rgb, depth colour map, target mask) of a seeded arm_sim scene. OpenCV only here.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(scene_pictures scene_pictures.cpp)
target_include_directories(scene_pictures SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(scene_pictures PRIVATE agdds_arm_sim CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs)
