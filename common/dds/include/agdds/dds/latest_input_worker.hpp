#pragma once
// One worker thread for work where the newest input is the one that matters (the map of the
// current episode, grasps for the latest map). Latest input wins:
//  - an input submitted while a job runs waits in a single slot; a newer one replaces it;
//  - the running job is cancelled when the new input supersedes it (`supersedes(running, newer)`;
//    every newer input does when none is given) and on stop();
//  - a job sees cancellation through `cancelled` and should return soon after it turns true.
// No DDS here; ServiceRuntime::start_worker wires the hooks to the service status (BUSY while a job
// runs) and the error log.
//
// Threads: `job` and the hooks run on the worker thread only, one job at a time; submit() and
// stop() may be called from any thread (DDS listener threads, typically).

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace agdds::dds {

template <class Input>
class LatestInputWorker {
 public:
  using Job = std::function<void(const Input& input, const std::atomic<bool>& cancelled)>;
  /// True when `newer` makes the running job's result useless (e.g. a new episode).
  using Supersedes = std::function<bool(const Input& running, const Input& newer)>;

  struct Hooks {
    std::function<void()> started;                       ///< before each job
    std::function<void()> finished;                      ///< after each job, also after a throw
    std::function<void(const std::string&)> job_failed;  ///< a job threw (a bug): its what()
  };

  LatestInputWorker(Job job, Supersedes supersedes = nullptr, Hooks hooks = {})
      : job_(std::move(job)), supersedes_(std::move(supersedes)), hooks_(std::move(hooks)), thread_([this] { loop(); }) {}
  ~LatestInputWorker() { stop(); }
  LatestInputWorker(const LatestInputWorker&) = delete;
  LatestInputWorker& operator=(const LatestInputWorker&) = delete;

  /// Queues `input` (replacing any input still waiting) and cancels the running job if `input`
  /// supersedes it. Ignored after stop().
  void submit(Input input) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
      if (running_ && (!supersedes_ || supersedes_(*running_, input))) cancelled_ = true;
      pending_ = std::move(input);
    }
    cv_.notify_all();
  }

  /// Cancels the running job, drops the waiting input, joins the thread. Idempotent.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      cancelled_ = true;
      pending_.reset();
    }
    cv_.notify_all();
    if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
  }

  /// Blocks until no job runs and none waits (tests).
  void wait_idle() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return stopping_ || (!running_ && !pending_); });
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [&] { return stopping_ || pending_.has_value(); });
      if (stopping_) break;
      running_ = std::move(pending_);
      pending_.reset();
      cancelled_ = false;
      lock.unlock();
      if (hooks_.started) hooks_.started();
      try {
        job_(*running_, cancelled_);
      } catch (const std::exception& e) {
        if (hooks_.job_failed) hooks_.job_failed(e.what());
      } catch (...) {
        if (hooks_.job_failed) hooks_.job_failed("a non-standard exception");
      }
      if (hooks_.finished) hooks_.finished();
      lock.lock();
      running_.reset();
      cv_.notify_all();
    }
    running_.reset();
    cv_.notify_all();
  }

  const Job job_;
  const Supersedes supersedes_;
  const Hooks hooks_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Input> pending_;
  std::optional<Input> running_;  ///< guarded by mutex_; the job gets a reference to it
  std::atomic<bool> cancelled_{false};
  bool stopping_ = false;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace agdds::dds
