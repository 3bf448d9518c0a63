#pragma once
// Typed writers and readers for catalogue topics, with QoS from the "<class>.writer/.reader"
// profiles. A Reader either calls a callback for each sample (on a DDS thread: keep it short and
// hand heavy work to a SerialExecutor) or queues samples for take()/wait_for().

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <spdlog/spdlog.h>

#include "agdds/dds/node.hpp"

namespace agdds::dds {

using Millis = std::chrono::milliseconds;

/// Polls `done` every few milliseconds until it holds or the timeout passes.
inline bool poll_until(const std::function<bool()>& done, Millis timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(Millis(5));
  }
  return true;
}

template <class T>
class Writer : private eprosima::fastdds::dds::DataWriterListener {
 public:
  using QosTweak = std::function<void(eprosima::fastdds::dds::DataWriterQos&)>;

  /// Creates the writer with the "<qos>.writer" profile of the topic; `tweak` may adjust that QoS
  /// (benchmarks only: services keep QoS in the XML). Throws on failure.
  Writer(Node& node, const TopicSpec<T>& spec, const QosTweak& tweak = nullptr) : node_(node), name_(spec.name) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::DataWriterQos qos;
    const std::string profile = spec.qos + ".writer";
    if (node.publisher()->get_datawriter_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no DDS profile '" + profile + "' for topic " + spec.name);
    if (tweak) tweak(qos);
    last_match_ns_ = steady_ns();  // a match right after creation counts from here, listener or not
    writer_ = node.publisher()->create_datawriter(node.topic(spec), qos, this);
    if (!writer_) throw std::runtime_error("cannot create writer for " + spec.name + node.refusal_hint("publishing"));
  }
  ~Writer() override {
    writer_->set_listener(nullptr);
    node_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes one sample. Returns false (and logs why) when Fast DDS refuses it, e.g. when a
  /// reliable reader keeps the history full past max_blocking_time.
  bool write(const T& sample) {
    if (writer_->write(const_cast<T*>(&sample))) return true;
    spdlog::warn("dds: write on {} failed", name_);
    return false;
  }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  bool wait_for_readers(int n, Millis timeout) const {
    return poll_until([&] { return matched_readers() >= n; }, timeout);
  }
  /// Blocks until every reliable reader acknowledged what was written (or the timeout).
  bool wait_for_acknowledgments(Millis timeout) {
    eprosima::fastrtps::Duration_t d(static_cast<int32_t>(timeout.count() / 1000),
                                     static_cast<uint32_t>((timeout.count() % 1000) * 1000000));
    return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  const std::string& topic_name() const { return name_; }
  eprosima::fastdds::dds::DataWriter* raw() { return writer_; }
  /// How long ago this writer last matched a new reader (or was made, before its first match).
  std::chrono::nanoseconds since_last_match() const { return std::chrono::nanoseconds(steady_ns() - last_match_ns_.load()); }

 private:
  static int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& info) override {
    if (info.current_count_change > 0) last_match_ns_ = steady_ns();
  }

  Node& node_;
  std::string name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<int64_t> last_match_ns_{0};  ///< steady clock of the last new match (or the creation)
};

template <class T>
class Reader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&)>;
  using QosTweak = std::function<void(eprosima::fastdds::dds::DataReaderQos&)>;

  /// Creates the reader with the "<qos>.reader" profile. With a callback, each sample is passed
  /// to it on the DDS listener thread; without, samples queue (up to `max_queue`, oldest dropped
  /// with a warning) for take() and wait_for().
  Reader(Node& node, const TopicSpec<T>& spec, Callback callback = nullptr, size_t max_queue = 256,
         const QosTweak& tweak = nullptr)
      : node_(node), name_(spec.name), callback_(std::move(callback)), max_queue_(max_queue) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::DataReaderQos qos;
    const std::string profile = spec.qos + ".reader";
    if (node.subscriber()->get_datareader_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no DDS profile '" + profile + "' for topic " + spec.name);
    if (tweak) tweak(qos);
    reader_ = node.subscriber()->create_datareader(node.topic(spec), qos, this);
    if (!reader_) throw std::runtime_error("cannot create reader for " + spec.name + node.refusal_hint("subscribing to"));
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    node_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// The oldest queued sample, waiting up to `timeout` for one.
  std::optional<T> take(Millis timeout) {
    return wait_for([](const T&) { return true; }, timeout);
  }

  /// The first queued sample satisfying `pred`, waiting up to `timeout`. Samples before it that
  /// do not match stay queued.
  std::optional<T> wait_for(const std::function<bool(const T&)>& pred, Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        if (pred(*it)) {
          T out = std::move(*it);
          queue_.erase(it);
          return out;
        }
      }
      if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) {
        // One last scan after the timeout, for a sample that came with the wake-up.
        for (auto it = queue_.begin(); it != queue_.end(); ++it)
          if (pred(*it)) {
            T out = std::move(*it);
            queue_.erase(it);
            return out;
          }
        return std::nullopt;
      }
    }
  }

  /// Every queued sample, oldest first, without waiting.
  std::vector<T> take_all() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<T> out(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
    queue_.clear();
    return out;
  }

  size_t queued() {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
  uint64_t received() const { return received_; }

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  bool wait_for_writers(int n, Millis timeout) const {
    return poll_until([&] { return matched_writers() >= n; }, timeout);
  }
  /// How many matched writers have gone away since the reader was made (closed, or their
  /// participant's lease ran out): a request/reply client sees its server leave by it.
  int writers_gone() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.total_count - s.current_count;
  }
  const std::string& topic_name() const { return name_; }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    T sample;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received_;
      if (callback_) {
        try {
          callback_(sample);
        } catch (const std::exception& e) {
          spdlog::error("dds: handler for {} threw: {}", name_, e.what());
        }
        continue;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.size() >= max_queue_) {
        // Logged at the 1st, 10th, 100th, ... drop: a reader nobody drains must not flood the log.
        if (++dropped_ == next_drop_warning_) {
          spdlog::warn("dds: reader queue of {} full ({}), dropping the oldest sample ({} dropped so far)", name_,
                       max_queue_, dropped_);
          next_drop_warning_ *= 10;
        }
        queue_.pop_front();
      }
      queue_.push_back(std::move(sample));
      cv_.notify_all();
    }
  }

  Node& node_;
  std::string name_;
  Callback callback_;
  size_t max_queue_;
  uint64_t dropped_ = 0, next_drop_warning_ = 1;  // guarded by mutex_
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  std::atomic<uint64_t> received_{0};
};

}  // namespace agdds::dds
