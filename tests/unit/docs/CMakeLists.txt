# Documentation the code points at: every "method.md section N" comment names a section of
# docs/method.md that exists, and no comment points outside the repository.
agdds_unit_test(NAME test_method_sections SOURCES test_method_sections.cpp)
target_compile_definitions(test_method_sections PRIVATE AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The figure blocks of docs/ and tools/update-figures.sh, which writes them (a quick run of
# splat_bench into a copy of docs/splatting.md).
agdds_unit_test(NAME test_figure_blocks SOURCES test_figure_blocks.cpp)
target_compile_definitions(test_figure_blocks PRIVATE AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" AGDDS_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_figure_blocks splat_bench agdds_speed_probe)
