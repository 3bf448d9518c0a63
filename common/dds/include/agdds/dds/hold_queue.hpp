#pragma once
// Samples that arrive before what they belong to: a frame of an episode whose scene has not come
// yet (across hosts the topics of one data flow match in no guaranteed order, so the first frame
// can overtake the scene). hold() keeps a sample for up to `hold_for`; take_if() hands back the
// held samples that a context which just arrived releases, in arrival order; a sample still held
// after `hold_for` goes to `on_expired`, which refuses it with the reason. No DDS here.
//
// Threads: hold(), take_if() and size() from any thread (DDS listener threads, typically; a caller
// may hold its own lock around them, so a check and the hold are one step for it). `on_expired`
// runs on the queue's own timer thread, never under the queue's lock. The destructor joins that
// thread and drops what is still held without calling `on_expired`.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace agdds::dds {

template <class T>
class HoldQueue {
 public:
  using Clock = std::chrono::steady_clock;

  HoldQueue(std::chrono::milliseconds hold_for, std::size_t capacity, std::function<void(T)> on_expired)
      : hold_for_(hold_for), capacity_(capacity), on_expired_(std::move(on_expired)), thread_([this] { expire_loop(); }) {}
  ~HoldQueue() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  HoldQueue(const HoldQueue&) = delete;
  HoldQueue& operator=(const HoldQueue&) = delete;

  /// Holds `sample`; false (not held) when `capacity` samples wait already.
  bool hold(T sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_ || held_.size() >= capacity_) return false;
      held_.push_back({Clock::now() + hold_for_, std::move(sample)});
    }
    cv_.notify_all();
    return true;
  }

  /// Removes and returns the held samples for which `released(sample)` is true, oldest first.
  template <class Pred>
  std::vector<T> take_if(Pred released) {
    std::vector<T> out;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = held_.begin(); it != held_.end();) {
      if (released(it->sample)) {
        out.push_back(std::move(it->sample));
        it = held_.erase(it);
      } else {
        ++it;
      }
    }
    return out;
  }

  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return held_.size();
  }
  std::chrono::milliseconds hold_for() const { return hold_for_; }

 private:
  struct Held {
    Clock::time_point due;
    T sample;
  };

  void expire_loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      if (held_.empty()) {
        cv_.wait(lock);
        continue;
      }
      // Samples are held for the same time, so the oldest is due first.
      if (Clock::now() < held_.front().due) {
        cv_.wait_until(lock, held_.front().due);
        continue;
      }
      T expired = std::move(held_.front().sample);
      held_.pop_front();
      lock.unlock();
      on_expired_(std::move(expired));
      lock.lock();
    }
  }

  const std::chrono::milliseconds hold_for_;
  const std::size_t capacity_;
  const std::function<void(T)> on_expired_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Held> held_;
  bool stopping_ = false;
  std::thread thread_;  // last: starts after the fields it reads
};

}  // namespace agdds::dds
