agdds_unit_test(NAME test_launch_spec SOURCES test_launch_spec.cpp LIBS agdds_launch_spec)
target_compile_definitions(test_launch_spec PRIVATE AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
