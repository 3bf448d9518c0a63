# MCAP (https://mcap.dev/spec) writer and reader, written from the specification; no DDS.
# Chunks may be zstd or lz4 compressed (Debian's libzstd-dev, liblz4-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(AGDDS_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(AGDDS_LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(agdds_mcap
  src/crc32.cpp
  src/byte_codec.cpp
  src/compression.cpp
  src/writer.cpp
  src/reader.cpp
  src/recording_files.cpp)
target_include_directories(agdds_mcap PUBLIC include)
target_link_libraries(agdds_mcap PRIVATE PkgConfig::AGDDS_ZSTD PkgConfig::AGDDS_LZ4)
