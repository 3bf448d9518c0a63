# tests/unit/<component>: unit tests of the algorithm libraries (no DDS unless the component is DDS).
# tests/contract: each service started as a real process and driven over DDS.

# How ctest schedules the suite: each contract test takes one "dds" slot and a SERIAL one (timing,
# throughput) takes all of them. Unit tests take none, so they fill the cores a SERIAL test leaves
# idle. There is one slot more than cores: contract tests wait on discovery and on their services
# more than they compute (the whole suite at ctest -j2 kept 0.9 of 2 cores busy), and
# tools/run-tests.sh runs ctest with as many jobs. Plain `ctest -jN` reads the spec: CMake writes
# CTEST_RESOURCE_SPEC_FILE into this directory's CTestTestfile.cmake.
cmake_host_system_information(RESULT cores QUERY NUMBER_OF_LOGICAL_CORES)
math(EXPR slots "${cores} + 1")
set(AGDDS_TEST_DDS_SLOTS ${slots} CACHE STRING "contract tests that may run at once (ctest -j should be at least this)")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ctest-resources.json
     "{\"version\": {\"major\": 1, \"minor\": 0}, \"local\": [{\"dds\": [{\"id\": \"0\", \"slots\": ${AGDDS_TEST_DDS_SLOTS}}]}]}\n")
set(CTEST_RESOURCE_SPEC_FILE ${CMAKE_CURRENT_BINARY_DIR}/ctest-resources.json)

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(contract)
