#pragma once
// Writes an MCAP file: magic and Header, Schema and Channel records in the data section, Messages
// in Chunks (optionally compressed, CRC'd) each followed by its Message Index records, then on
// close() DataEnd, the summary (Schemas, Channels, Statistics, Chunk Indexes), Summary Offsets,
// Footer and magic. Every completed chunk is flushed to the file, so a writer that dies leaves a
// file readable up to its last complete chunk.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "agdds/mcap/records.hpp"

namespace agdds::mcap {

struct WriterOptions {
  std::string profile;                      ///< Header profile ("" for none)
  std::string library = "agdds_mcap";       ///< Header library
  Compression compression = Compression::kNone;
  uint64_t chunk_size_bytes = 4 << 20;      ///< a chunk is closed once its records reach this size
};

/// Not thread-safe: callers serialise access.
class Writer {
 public:
  /// Creates (truncates) `path` and writes magic and Header. Throws McapError when it cannot.
  Writer(const std::string& path, const WriterOptions& options = {});
  /// Closes the file (see close()); errors are swallowed here, call close() to see them.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Adds a schema and returns its id (1, 2, ...). `encoding` e.g. "omgidl", `data` the schema text.
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::vector<uint8_t>& data);
  /// Adds a channel and returns its id (0, 1, ...). `schema_id` 0 means no schema.
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// Appends a message to the open chunk (closing the chunk first when it is full). Precondition:
  /// `channel_id` came from add_channel(). Throws McapError on an unknown channel or a write failure
  /// (e.g. a full disk); after a write failure the writer refuses further messages.
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
             const uint8_t* data, size_t size);
  void write(const Message& m) { write(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data.data(), m.data.size()); }

  /// Writes the open chunk (if any) and its message indexes, and flushes the file to the OS.
  void flush_chunk();
  /// True while messages wait in an unwritten chunk.
  bool chunk_pending() const { return !chunk_records_.empty(); }
  /// Flushes the chunk, writes DataEnd, summary, summary offsets, footer and magic, closes the file.
  /// Idempotent. Throws McapError on a write failure (the file then ends at the last complete chunk).
  void close();

  uint64_t message_count() const { return stats_.message_count; }
  /// Bytes written to the file so far (not counting the open chunk).
  uint64_t file_bytes() const { return offset_; }
  /// Uncompressed bytes of the records in the open chunk.
  uint64_t pending_chunk_bytes() const { return chunk_records_.size(); }
  const std::string& path() const { return path_; }

 private:
  void put(const uint8_t* data, size_t size);
  void put_record(Opcode op, const std::vector<uint8_t>& body);

  std::string path_;
  WriterOptions options_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  uint64_t offset_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk: its serialized records and, per channel, (log time, offset in the records).
  std::vector<uint8_t> chunk_records_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
};

}  // namespace agdds::mcap
