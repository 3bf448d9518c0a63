#pragma once
// Records DDS topics into one MCAP file: per topic an opaque reader (QoS from the topic's
// "<class>.reader" profile) whose samples go, as serialized CDR, to a channel of the file, with
// the receive time as log time and the writer's source timestamp as publish time.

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
  uint64_t file_bytes() const;

 private:
  class Tap;
  void on_sample(uint16_t channel, uint32_t sequence, uint64_t publish_time_ns, const std::vector<uint8_t>& bytes);

  dds::Node& node_;
  mutable std::mutex mutex_;
  std::unique_ptr<mcap::Writer> writer_;
  std::vector<std::unique_ptr<Tap>> taps_;
  std::chrono::steady_clock::time_point chunk_opened_;
  bool chunk_open_ = false;
  std::string error_;
  std::atomic<uint64_t> messages_{0};
  bool stopped_ = false;
};

}  // namespace agdds::recorder
