#include "topic_recorder.hpp"

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <spdlog/spdlog.h>

#include "agdds/mcap/recording_files.hpp"
#include "idl_schema.hpp"
#include "opaque_type.hpp"

namespace agdds::recorder {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

uint64_t wall_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

std::map<std::string, std::string> qos_metadata(const dds::TopicInfo& t, const fdds::DataReaderQos& q) {
  return {{"qos_class", t.qos},
          {"type_name", t.type_name},
          {"reliability", q.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT"},
          {"durability", q.durability().kind == fdds::TRANSIENT_LOCAL_DURABILITY_QOS ? "TRANSIENT_LOCAL"
                         : q.durability().kind == fdds::VOLATILE_DURABILITY_QOS       ? "VOLATILE"
                                                                                       : "OTHER"},
          {"history", q.history().kind == fdds::KEEP_ALL_HISTORY_QOS ? "KEEP_ALL"
                                                                       : "KEEP_LAST " + std::to_string(q.history().depth)}};
}

}  // namespace

// One subscribed topic: its reader, its channel, and the listener that forwards samples.
class TopicRecorder::Tap : public fdds::DataReaderListener {
 public:
  Tap(TopicRecorder& owner, const dds::TopicInfo& topic, uint16_t channel, const fdds::DataReaderQos& qos)
      : owner_(owner), topic_(topic.name), channel_(channel) {
    fdds::Topic* t = owner.node_.topic_by_type(
        topic.name, [&] { return fdds::TypeSupport(new OpaqueType(topic.type_name)); });
    reader_ = owner.node_.subscriber()->create_datareader(t, qos, this);
    if (!reader_)
      throw std::runtime_error("recorder: cannot create a reader for " + topic.name + owner.node_.refusal_hint("subscribing to"));
  }
  void remove() {
    if (!reader_) return;
    reader_->set_listener(nullptr);
    owner_.node_.subscriber()->delete_datareader(reader_);
    reader_ = nullptr;
  }
  ~Tap() override { remove(); }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      owner_.on_sample(channel_, sequence_++, static_cast<uint64_t>(info.source_timestamp.to_ns()), sample_.bytes);
    }
  }
  // Samples the writer no longer had when this reader asked for them (a KEEP_LAST writer's history
  // moved on while the recorder fell behind): never in the file, so they are counted and said.
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    const uint64_t before = owner_.lost_.fetch_add(static_cast<uint64_t>(s.total_count_change));
    if (before == 0)
      spdlog::warn("recorder: {}: {} sample(s) LOST before they reached the recorder (the writer's history moved on "
                   "while the recorder fell behind); the total is logged at exit", topic_, s.total_count_change);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    spdlog::info("recorder: {} matched {} writer(s)", topic_, s.current_count);
  }

 private:
  TopicRecorder& owner_;
  std::string topic_;
  uint16_t channel_;
  uint32_t sequence_ = 0;
  SerializedSample sample_;
  fdds::DataReader* reader_ = nullptr;
};

TopicRecorder::TopicRecorder(dds::Node& node, const std::vector<dds::TopicInfo>& topics, const RecorderOptions& options)
    : node_(node), options_(options) {
  std::map<std::string, uint16_t> schema_ids;
  std::vector<fdds::DataReaderQos> reader_qos;
  for (const dds::TopicInfo& t : topics) {
    fdds::DataReaderQos qos;
    const std::string profile = t.qos + ".reader";
    if (node.subscriber()->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("recorder: no DDS profile '" + profile + "' for topic " + t.name);
    // The opaque type has no fixed size: payloads must grow to whatever arrives.
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    if (!schema_ids.count(t.type_name)) {
      const std::string idl = idl_schema_for(t.type_name);
      schemas_.push_back({t.type_name, std::vector<uint8_t>(idl.begin(), idl.end())});
      schema_ids[t.type_name] = static_cast<uint16_t>(schemas_.size());  // the writer numbers schemas 1, 2, ...
    }
    channels_.push_back({schema_ids[t.type_name], t.name, qos_metadata(t, qos)});
    reader_qos.push_back(qos);
  }
  open_part();
  writer_thread_ = std::thread([this] { write_loop(); });
  // Subscribe only once every channel exists: samples may arrive as soon as a reader is created.
  try {
    for (size_t i = 0; i < topics.size(); ++i)
      taps_.push_back(std::make_unique<Tap>(*this, topics[i], static_cast<uint16_t>(i), reader_qos[i]));
  } catch (...) {
    for (auto& tap : taps_) tap->remove();
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      stop_writing_ = true;
    }
    queue_cv_.notify_one();
    writer_thread_.join();
    throw;
  }
}

void TopicRecorder::open_part() {
  mcap::WriterOptions wo;
  wo.profile = "";  // no well-known MCAP profile fits DDS CDR (ros2 is for ROS 2 types)
  wo.library = "agdds_record";
  wo.compression = options_.compression;
  wo.chunk_size_bytes = options_.chunk_size_bytes;
  const bool split = options_.split_size_bytes > 0 || options_.split_duration_ns > 0;
  const std::string path =
      split ? mcap::split_part_path(options_.output_path, static_cast<uint32_t>(files_.size())) : options_.output_path;
  writer_ = std::make_unique<mcap::Writer>(path, wo);
  files_.push_back(path);
  for (const SchemaRecord& s : schemas_) writer_->add_schema(s.name, "omgidl", s.idl);
  for (const ChannelRecord& c : channels_) writer_->add_channel(c.schema_id, c.topic, "cdr", c.metadata);
  writer_->flush_chunk();
}

bool TopicRecorder::part_full(uint64_t log_time_ns) const {
  if (writer_->message_count() == 0) return false;  // a part holds at least one message
  if (options_.split_size_bytes > 0 && writer_->file_bytes() + writer_->pending_chunk_bytes() >= options_.split_size_bytes)
    return true;
  return options_.split_duration_ns > 0 && log_time_ns >= part_first_log_ns_ + options_.split_duration_ns;
}

TopicRecorder::~TopicRecorder() {
  try {
    stop();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
}

void TopicRecorder::on_sample(uint16_t channel, uint32_t sequence, uint64_t publish_time_ns, std::vector<uint8_t>& bytes) {
  const uint64_t log_time_ns = wall_ns();
  if (failed_) return;
  std::lock_guard<std::mutex> lock(queue_mutex_);
  if (queued_bytes_ + bytes.size() > options_.max_queue_bytes) {
    ++dropped_;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_drop_warning_ > std::chrono::seconds(1)) {
      last_drop_warning_ = now;
      spdlog::warn("recorder: write queue full ({:.1f} MiB): dropping samples ({} so far); the disk is too slow",
                   static_cast<double>(queued_bytes_) / 1048576.0, dropped_.load());
    }
    return;
  }
  std::vector<uint8_t> buffer;
  if (!spare_buffers_.empty()) {
    buffer.swap(spare_buffers_.back());
    spare_buffers_.pop_back();
  }
  buffer.swap(bytes);  // the reader's next sample is assigned into the spare's capacity
  queued_bytes_ += buffer.size();
  peak_queue_bytes_ = std::max(peak_queue_bytes_, queued_bytes_);
  queue_.push_back({channel, sequence, log_time_ns, publish_time_ns, std::move(buffer)});
  queue_cv_.notify_one();
}

void TopicRecorder::write_loop() {
  std::deque<Pending> batch;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait(lock, [&] { return stop_writing_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stop requested and everything written
      batch.swap(queue_);
    }
    for (Pending& p : batch) write_one(p);
    std::lock_guard<std::mutex> lock(queue_mutex_);
    for (Pending& p : batch) {
      queued_bytes_ -= p.bytes.size();
      if (spare_buffers_.size() < 4) spare_buffers_.push_back(std::move(p.bytes));
    }
    batch.clear();
  }
}

void TopicRecorder::write_one(const Pending& p) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_.empty() || !writer_) return;
  const auto start = std::chrono::steady_clock::now();
  try {
    if (part_full(p.log_time_ns)) {
      const std::string closed = writer_->path();
      const uint64_t closed_messages = writer_->message_count();
      writer_->close();
      closed_parts_bytes_ += writer_->file_bytes();
      chunk_open_ = false;
      open_part();
      spdlog::info("recorder: closed part {} ({} messages); recording into {}", closed, closed_messages, writer_->path());
    }
    if (writer_->message_count() == 0) part_first_log_ns_ = p.log_time_ns;
    if (!chunk_open_) {
      chunk_open_ = true;
      chunk_opened_ = std::chrono::steady_clock::now();
    }
    writer_->write(p.channel, p.sequence, p.log_time_ns, p.publish_time_ns, p.bytes.data(), p.bytes.size());
    chunk_open_ = writer_->chunk_pending();
    ++messages_;
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_ = true;
    spdlog::error("recorder: {}: recording stops", error_);
  }
  max_write_ms_ = std::max(max_write_ms_, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

void TopicRecorder::flush_if_older_than(std::chrono::milliseconds max_age) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_.empty() || !writer_ || !chunk_open_ || std::chrono::steady_clock::now() - chunk_opened_ < max_age) return;
  try {
    writer_->flush_chunk();
    chunk_open_ = false;
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_ = true;
    spdlog::error("recorder: {}: recording stops", error_);
  }
}

void TopicRecorder::stop() {
  if (stopped_) return;
  stopped_ = true;
  for (auto& tap : taps_) tap->remove();  // no callback may run while the file closes
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stop_writing_ = true;
  }
  queue_cv_.notify_one();
  if (writer_thread_.joinable()) writer_thread_.join();  // writes what was queued
  std::lock_guard<std::mutex> lock(mutex_);
  writer_->close();
}

uint64_t TopicRecorder::peak_queue_bytes() const {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  return peak_queue_bytes_;
}

std::string TopicRecorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

uint64_t TopicRecorder::file_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_parts_bytes_ + writer_->file_bytes();
}

double TopicRecorder::max_write_ms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return max_write_ms_;
}

std::vector<std::string> TopicRecorder::files() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return files_;
}

}  // namespace agdds::recorder
