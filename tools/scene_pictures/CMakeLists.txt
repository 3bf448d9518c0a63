# Writes PNGs (rgb, depth colour map with its legend, target mask) of a seeded arm_sim scene.
add_executable(scene_pictures scene_pictures.cpp)
target_link_libraries(scene_pictures PRIVATE agdds_arm_sim agdds_image_io agdds_cli)
