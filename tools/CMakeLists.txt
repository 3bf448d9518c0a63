# tools/: launcher, benchmarks, recorder/player, training. One folder per tool.
agdds_add_all_subdirectories()
