# Helpers shared by unit tests of several components.
# An OBJECT library: its operator new replacement must be linked into the test binary itself.
add_library(agdds_test_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(agdds_test_allocation_counter PUBLIC include)
