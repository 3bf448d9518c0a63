# Base64 (RFC 4648, with padding) for bytes carried in JSON: the grasp dataset's map points and
# the Foxglove export's images and point clouds.
add_library(agdds_base64 src/base64.cpp)
target_include_directories(agdds_base64 PUBLIC include)
