#pragma once
// Records DDS topics into an MCAP file: per topic an opaque reader (QoS from the topic's
// "<class>.reader" profile) whose samples go, as serialized CDR, to a channel of the file, with
// the receive time as log time and the writer's source timestamp as publish time.
// The DDS callbacks only hand each sample (its buffer, swapped, not copied) to a bounded queue;
// one writer thread copies them into chunks and writes the file. A file write that stalls (the
// kernel throttling dirty pages can block for 100+ ms) then no longer holds up DDS delivery,
// where a writer's KEEP_LAST history would overwrite what the recorder had not taken yet.
// With a split size or duration the recording is a series of complete files (parts), each with
// every schema and channel and its own summary; a part is closed and the next opened just before
// the message that would go past the limit, so every message is in exactly one part.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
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
  /// Samples waiting for the writer thread may hold this many bytes; a sample arriving when the
  /// queue is full is dropped and counted (dropped()).
  uint64_t max_queue_bytes = 512ull << 20;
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
  /// Deletes the readers, writes what is queued, then closes the file with its summary. Throws
  /// mcap::McapError when the file could not be completed (it then ends at its last complete chunk).
  void stop();

  /// The first write error (e.g. disk full), or empty.
  std::string error() const;
  /// Messages written into chunks (all parts).
  uint64_t messages() const { return messages_; }
  /// Samples dropped because the write queue was full.
  uint64_t dropped() const { return dropped_; }
  /// Samples DDS reported lost to the recorder's readers (on_sample_lost): sent by a writer but
  /// gone from its history before the recorder received them.
  uint64_t lost() const { return lost_; }
  /// The most bytes that waited in the write queue at once.
  uint64_t peak_queue_bytes() const;
  /// Bytes of all files (parts) so far.
  uint64_t file_bytes() const;
  /// The longest time the writer thread spent on one sample (its copy into the chunk, and the
  /// chunk's write to the file or the part's rotation when it came to that), in ms.
  double max_write_ms() const;
  /// The files written so far, in order (one unless splitting).
  std::vector<std::string> files() const;

 private:
  class Tap;
  struct Pending {
    uint16_t channel;
    uint32_t sequence;
    uint64_t log_time_ns, publish_time_ns;
    std::vector<uint8_t> bytes;
  };
  /// DDS thread: queues the sample, swapping `bytes` with a spare buffer of the writer thread.
  void on_sample(uint16_t channel, uint32_t sequence, uint64_t publish_time_ns, std::vector<uint8_t>& bytes);
  /// Writer thread: writes queued samples until stop() and the queue is empty.
  void write_loop();
  void write_one(const Pending& p);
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
  double max_write_ms_ = 0;
  std::vector<std::unique_ptr<Tap>> taps_;
  std::chrono::steady_clock::time_point chunk_opened_;
  bool chunk_open_ = false;
  std::string error_;
  std::atomic<bool> failed_{false};
  std::atomic<uint64_t> messages_{0};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> lost_{0};
  bool stopped_ = false;

  // The write queue; queue_mutex_ is never held while writing (mutex_ guards the writer).
  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Pending> queue_;
  std::vector<std::vector<uint8_t>> spare_buffers_;  ///< returned by the writer thread for reuse
  uint64_t queued_bytes_ = 0, peak_queue_bytes_ = 0;
  bool stop_writing_ = false;
  std::chrono::steady_clock::time_point last_drop_warning_;
  std::thread writer_thread_;
};

}  // namespace agdds::recorder
