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
  std::string path;
  uint64_t file_bytes = 0;
  bool has_summary = false;
  std::string recovery_note;
  std::string compression;      ///< of the chunks, "none", or "mixed"
  uint64_t chunks = 0;
  uint64_t messages = 0;
  uint64_t start_ns = 0, end_ns = 0;
  std::vector<TopicSummary> topics;  ///< by topic name
};

/// Summarises `reader` (reads every message to sum sizes). Throws mcap::McapError on corrupt data.
RecordingSummary summarize(const mcap::Reader& reader, const std::string& path);

/// The human-readable report.
std::string format_summary(const RecordingSummary& s);

}  // namespace agdds::mcap_info
