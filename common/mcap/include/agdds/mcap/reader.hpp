#pragma once
// Reads an MCAP file. A complete file is read through its summary (schemas, channels, statistics,
// chunk indexes; CRC checked). A file without a usable footer, e.g. from a recorder that was
// killed, is scanned record by record up to the last complete record, so every complete chunk
// is recovered. Chunks are CRC-checked when decompressed. Corrupt data throws McapError.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "agdds/mcap/records.hpp"

namespace agdds::mcap {

class Reader {
 public:
  /// Maps `path` and reads its summary (or scans it). Throws McapError when the file is not MCAP,
  /// is corrupt, or cannot be read.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// True when the file ends with a footer and magic and its summary section was used.
  bool has_summary() const { return has_summary_; }
  /// Empty for a complete file; otherwise what was recovered, e.g. "truncated at byte N ...".
  const std::string& recovery_note() const { return recovery_note_; }

  const Header& header() const { return header_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  /// From the summary, or counted while scanning a file without one.
  const Statistics& statistics() const { return stats_; }
  /// From the summary, or rebuilt while scanning.
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  uint64_t file_size() const { return size_; }

  /// Calls `fn` for every message in file order (chunk by chunk). Throws McapError on a corrupt
  /// chunk (bad CRC, bad compression, malformed records).
  void for_each_message(const std::function<void(const Message&)>& fn) const;

  /// Checks every Message Index record of every chunk: each entry must point at a Message record
  /// of its channel with its log time, and entries must cover all messages of the chunk. Returns
  /// the number of entries checked; throws McapError on the first mismatch.
  uint64_t verify_message_indexes() const;

 private:
  void read_summary();
  void scan_data_section();
  std::vector<uint8_t> chunk_records(uint64_t chunk_offset) const;

  int fd_ = -1;
  const uint8_t* data_ = nullptr;
  uint64_t size_ = 0;
  std::string path_;
  bool has_summary_ = false;
  std::string recovery_note_;
  Header header_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<uint64_t> loose_message_offsets_;  ///< Message records outside chunks
};

}  // namespace agdds::mcap
