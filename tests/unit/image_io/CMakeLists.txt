# image_io's conversions; the 16-bit depth PNG is read back with OpenCV (found here because its
# targets are local to common/image_io).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
agdds_unit_test(NAME test_image_io SOURCES test_image_io.cpp LIBS agdds_image_io opencv_core opencv_imgcodecs)
target_include_directories(test_image_io PRIVATE ${OpenCV_INCLUDE_DIRS})
