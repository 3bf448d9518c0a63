# One folder per component under test.
agdds_add_all_subdirectories()
