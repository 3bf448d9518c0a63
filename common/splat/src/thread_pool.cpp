#include "agdds/splat/thread_pool.hpp"

#include <stdexcept>

namespace agdds::splat {

ThreadPool::ThreadPool(int thread_count) {
  if (thread_count < 1) throw std::invalid_argument("ThreadPool: thread_count must be >= 1");
  workers_.reserve(thread_count - 1);
  for (int i = 1; i < thread_count; ++i) workers_.emplace_back([this, i] { work_loop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::drain(int thread_index) {
  for (int t = next_task_.fetch_add(1, std::memory_order_relaxed); t < task_count_;
       t = next_task_.fetch_add(1, std::memory_order_relaxed))
    fn_(ctx_, t, thread_index);
}

void ThreadPool::run(int task_count, void* ctx, TaskFn fn) {
  if (workers_.empty()) {
    for (int t = 0; t < task_count; ++t) fn(ctx, t, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ctx_ = ctx;
    fn_ = fn;
    task_count_ = task_count;
    next_task_.store(0, std::memory_order_relaxed);
    busy_workers_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_cv_.notify_all();
  drain(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [this] { return busy_workers_ == 0; });
}

void ThreadPool::work_loop(int thread_index) {
  unsigned long seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    drain(thread_index);
    bool last = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last = --busy_workers_ == 0;
    }
    if (last) done_cv_.notify_one();
  }
}

}  // namespace agdds::splat
