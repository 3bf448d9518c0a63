# common/: what several services share. Each sub-folder is one library.
agdds_add_all_subdirectories()
