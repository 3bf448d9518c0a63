agdds_unit_test(NAME test_image_io SOURCES test_image_io.cpp LIBS agdds_image_io)
