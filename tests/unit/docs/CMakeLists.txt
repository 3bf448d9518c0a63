# Documentation the code points at: every "method.md section N" comment names a section of
# docs/method.md that exists, and no comment points outside the repository.
agdds_unit_test(NAME test_method_sections SOURCES test_method_sections.cpp)
target_compile_definitions(test_method_sections PRIVATE AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
