# agdds_play: republishes the serialized CDR of an MCAP recording (agdds_record) with its original
# timing, through the same opaque type-name-only TopicDataType as the recorder.
add_executable(agdds_play agdds_play.cpp)
target_link_libraries(agdds_play PRIVATE agdds_dds_opaque agdds_dds agdds_mcap)
