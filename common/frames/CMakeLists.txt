# Camera frames as several services and tools use them: the 8-bit RgbdFrame a sensor produces,
# the float TrainingFrame maps are trained on and compared with (downsampling, PSNR), and the
# camera-vs-map pictures. No DDS (message conversions: common/msg_convert/frame_convert.hpp).
add_library(agdds_frames src/rgbd_frame.cpp src/training_frame.cpp src/map_pictures.cpp)
target_include_directories(agdds_frames PUBLIC include)
target_link_libraries(agdds_frames PUBLIC agdds_camera agdds_geometry agdds_splat agdds_image_io)
