#pragma once
// The MCAP records this project writes and reads (https://mcap.dev/spec), as plain structs, and
// the error every MCAP function throws on bad input.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace agdds::mcap {

/// Thrown on malformed, truncated or corrupt input and on I/O failures, with the reason and,
/// where it applies, the byte offset.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "\x89MCAP0\r\n": the first and last 8 bytes of every file.
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Chunk compression; the spec's names are "", "zstd" and "lz4" (LZ4 frame format).
enum class Compression { kNone, kZstd, kLz4 };

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  uint16_t id = 0;  ///< 0 is reserved for "no schema"
  std::string name;
  std::string encoding;
  std::vector<uint8_t> data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::vector<uint8_t> data;
};

struct ChunkIndex {
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  uint64_t chunk_start_offset = 0;  ///< of the Chunk record's opcode
  uint64_t chunk_length = 0;        ///< of the whole Chunk record
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

/// The spec's compression string for `c`.
std::string compression_name(Compression c);

/// Parses "none"/""/"zstd"/"lz4"; throws McapError for anything else.
Compression parse_compression(const std::string& name);

}  // namespace agdds::mcap
