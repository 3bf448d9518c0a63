agdds_unit_test(NAME test_base64 SOURCES test_base64.cpp LIBS agdds_base64)
