agdds_unit_test(NAME test_geometry SOURCES test_se3.cpp test_pinhole_camera.cpp LIBS agdds_geometry agdds_camera)
