agdds_unit_test(NAME test_mcap
  SOURCES test_crc32.cpp test_writer_reader.cpp
  LIBS agdds_mcap
  LABELS mcap)

# agdds_mcap_info as a process: summaries over several files, PNG and .ply export (PNGs read back
# with OpenCV, which is found here because its targets are local to common/image_io; the
# nerfstudio transforms.json with nlohmann json).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
# --foxglove: the converted file read back here, then (tests/node, where its npm packages are
# installed) with @mcap/core and validated against the published @foxglove/schemas.
agdds_unit_test(NAME test_mcap_export
  SOURCES test_export.cpp test_foxglove_export.cpp
  LIBS agdds_mcap agdds_msgs agdds_dds agdds_splat agdds_geometry agdds_base64 Eigen3::Eigen nlohmann_json::nlohmann_json
       opencv_core opencv_imgcodecs
  LABELS mcap)
target_include_directories(test_mcap_export PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(test_mcap_export PRIVATE AGDDS_BIN_AGDDS_MCAP_INFO="$<TARGET_FILE:agdds_mcap_info>"
                                                   AGDDS_NODE_PACKAGES_DIR="${CMAKE_SOURCE_DIR}/tests/node")
add_dependencies(test_mcap_export agdds_mcap_info)
