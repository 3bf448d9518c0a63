#pragma once
// What `agdds_mcap_info` prints about a recording: duration, start/end, counts, and per topic
// its type, message count, rate and bytes.

#include <cstdint>
#include <string>
#include <vector>

#include "agdds/mcap/reader.hpp"

namespace agdds::mcap_info {

struct TopicSummary {
  std::string topic;
  std::string type_name;        ///< schema name ("" without schema)
  std::string message_encoding;
  std::string qos_class;        ///< channel metadata "qos_class", if present
  uint64_t messages = 0;
  uint64_t bytes = 0;           ///< sum of message payload sizes
  double rate_hz = 0;           ///< messages / recording duration (0 for an instant recording)
};

struct RecordingSummary {
  std::vector<std::string> paths;  ///< the files of the recording, in order
  uint64_t file_bytes = 0;
  bool has_summary = false;     ///< every file has one
  std::string recovery_note;    ///< per file without summary: "<path>: <note>", one a line
  std::string compression;      ///< of the chunks, "none", or "mixed"
  uint64_t chunks = 0;
  uint64_t messages = 0;
  uint64_t start_ns = 0, end_ns = 0;
  std::vector<TopicSummary> topics;  ///< by topic name
};

/// Summarises `reader` (reads every message to sum sizes). Throws mcap::McapError on corrupt data.
RecordingSummary summarize(const mcap::Reader& reader, const std::string& path);

/// One recording made of several files (the parts of a split recording): topics merged by name,
/// counts and bytes summed, start/end over all files, rates over the whole duration.
RecordingSummary merge(const std::vector<RecordingSummary>& parts);

/// The human-readable report.
std::string format_summary(const RecordingSummary& s);

}  // namespace agdds::mcap_info
