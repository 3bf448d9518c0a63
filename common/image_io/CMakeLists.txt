# PNG pictures of RGB-D data (colour, depth colour map, target overlay, contact sheets).
# OpenCV stays inside this library: its headers are heavy and only the .cpp sees them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(agdds_image_io src/image_io.cpp)
target_include_directories(agdds_image_io PUBLIC include PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(agdds_image_io PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
