agdds_unit_test(NAME test_splat
  SOURCES test_thread_pool.cpp test_forward_render.cpp test_gradients.cpp test_thread_count.cpp
          test_fisher_diagonal.cpp test_allocation_free.cpp test_lane_paths.cpp
  LIBS agdds_splat agdds_test_allocation_counter)
# The 3DGS .ply export (ply_io), on its own so it builds without the renderer tests.
agdds_unit_test(NAME test_ply_io SOURCES test_ply_io.cpp LIBS agdds_splat LABELS splat)
