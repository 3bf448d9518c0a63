agdds_unit_test(NAME test_mcap
  SOURCES test_crc32.cpp test_writer_reader.cpp
  LIBS agdds_mcap
  LABELS mcap)
