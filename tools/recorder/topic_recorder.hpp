#pragma once
// Records DDS topics into an MCAP file: per topic an opaque reader (QoS from the topic's
// "<class>.reader" profile) whose samples go, as serialized CDR, to a channel of the file, with
// the receive time as log time and the writer's source timestamp as publish time.
// With a split size or duration the recording is a series of complete files (parts), each with
// every schema and channel and its own summary; a part is closed and the next opened just before
// the message that would go past the limit, so every message is in exactly one part.

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "agdds/dds/node.hpp"
#include "agdds/dds/topics.hpp"
#include "agdds/mcap/writer.hpp"

namespace agdds::recorder {

struct RecorderOptions {
  std::string output_path;
  mcap::Compression compression = mcap::Compression::kNone;
  uint64_t chunk_size_bytes = 4 << 20;
  /// 0: one file at output_path. Otherwise parts mcap::split_part_path(output_path, 0, 1, ...):
  /// the next part starts once a part holds this many bytes (data written plus the open chunk)...
  uint64_t split_size_bytes = 0;
  /// ...or once a message is logged this long after the part's first message.
  uint64_t split_duration_ns = 0;
};

class TopicRecorder {
 public:
  /// Opens the file and writes a schema ("omgidl", the IDL text) and a channel ("cdr", metadata
  /// with the QoS class and policies) per topic, then subscribes to each. Throws on any failure.
  TopicRecorder(dds::Node& node, const std::vector<dds::TopicInfo>& topics, const RecorderOptions& options);
  /// stop() if not done.
  ~TopicRecorder();
  TopicRecorder(const TopicRecorder&) = delete;
  TopicRecorder& operator=(const TopicRecorder&) = delete;

  /// Writes the open chunk if it is older than `max_age` (bounds what a crash can lose).
  void flush_if_older_than(std::chrono::milliseconds max_age);
  /// Deletes the readers, then closes the file with its summary. Throws mcap::McapError when the
  /// file could not be completed (it then ends at its last complete chunk).
  void stop();

  /// The first write error (e.g. disk full), or empty.
  std::string error() const;
  uint64_t messages() const { return messages_; }
  /// Bytes of all files (parts) so far.
  uint64_t file_bytes() const;
  /// The files written so far, in order (one unless splitting).
  std::vector<std::string> files() const;

 private:
  class Tap;
  void on_sample(uint16_t channel, uint32_t sequence, uint64_t publish_time_ns, const std::vector<uint8_t>& bytes);
  /// Creates the writer of the next part and writes every schema and channel into it (same ids).
  void open_part();
  /// True when the open part is at its split limit for a message logged at `log_time_ns`.
  bool part_full(uint64_t log_time_ns) const;

  struct SchemaRecord {
    std::string name;
    std::vector<uint8_t> idl;
  };
  struct ChannelRecord {
    uint16_t schema_id;
    std::string topic;
    std::map<std::string, std::string> metadata;
  };

  dds::Node& node_;
  mutable std::mutex mutex_;
  RecorderOptions options_;
  std::vector<SchemaRecord> schemas_;
  std::vector<ChannelRecord> channels_;
  std::unique_ptr<mcap::Writer> writer_;
  std::vector<std::string> files_;
  uint64_t closed_parts_bytes_ = 0;
  uint64_t part_first_log_ns_ = 0;
  std::vector<std::unique_ptr<Tap>> taps_;
  std::chrono::steady_clock::time_point chunk_opened_;
  bool chunk_open_ = false;
  std::string error_;
  std::atomic<uint64_t> messages_{0};
  bool stopped_ = false;
};

}  // namespace agdds::recorder
