# services/: one folder per service: algorithm library, DDS adapter, main.
agdds_add_all_subdirectories()
