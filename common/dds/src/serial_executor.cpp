#include "agdds/dds/serial_executor.hpp"

#include <spdlog/spdlog.h>

namespace agdds::dds {

SerialExecutor::SerialExecutor(size_t max_pending) : max_pending_(max_pending), worker_([this] { loop(); }) {}

SerialExecutor::~SerialExecutor() { stop(); }

void SerialExecutor::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && !worker_.joinable()) return;
    stopping_ = true;
    jobs_.clear();
  }
  cv_.notify_all();
  if (worker_.joinable() && worker_.get_id() != std::this_thread::get_id()) worker_.join();
}

bool SerialExecutor::try_submit(std::function<void()> job, std::function<void()> then) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return false;
    const size_t occupied = jobs_.size() + (running_job_ ? 1 : 0);
    if (occupied > max_pending_) return false;
    jobs_.push_back({std::move(job), std::move(then)});
  }
  cv_.notify_all();
  return true;
}

bool SerialExecutor::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_job_ || !jobs_.empty();
}

void SerialExecutor::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return stopping_ || (!running_job_ && jobs_.empty()); });
}

void SerialExecutor::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (stopping_) break;
    auto job = std::move(jobs_.front());
    jobs_.pop_front();
    running_job_ = true;
    lock.unlock();
    auto guarded = [](const std::function<void()>& f) {
      if (!f) return;
      try {
        f();
      } catch (const std::exception& e) {
        spdlog::error("executor: job threw: {}", e.what());
      } catch (...) {
        spdlog::error("executor: job threw a non-standard exception");
      }
    };
    guarded(job.work);
    lock.lock();
    running_job_ = false;
    lock.unlock();
    guarded(job.then);
    lock.lock();
    cv_.notify_all();
  }
  running_job_ = false;
  cv_.notify_all();
}

}  // namespace agdds::dds
