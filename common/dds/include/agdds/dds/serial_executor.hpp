#pragma once
// One worker thread that runs a service's jobs one at a time, in arrival order. A service with
// several request types shares one executor so that "busy" means the same thing for all of them
// (a camera move while a grasp executes is refused, not interleaved).

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace agdds::dds {

class SerialExecutor {
 public:
  /// `max_pending`: jobs that may wait while one runs; 0 means a job arriving while another runs
  /// is refused (try_submit returns false), so the caller can reply "busy" at once.
  explicit SerialExecutor(size_t max_pending = 0);
  ~SerialExecutor();  ///< finishes the running job, drops pending ones, joins
  SerialExecutor(const SerialExecutor&) = delete;
  SerialExecutor& operator=(const SerialExecutor&) = delete;

  /// Queues `job` unless the executor is full or stopping. Never blocks. `then` runs on the
  /// worker right after `job`, once the executor already counts as idle again: a server sends its
  /// reply there, so a client that sends its next request on receipt is never refused as busy.
  bool try_submit(std::function<void()> job, std::function<void()> then = nullptr);
  /// True while a job runs.
  bool busy() const;
  /// Blocks until no job runs or waits (for tests and orderly shutdown).
  void drain();
  void stop();

 private:
  void loop();
  const size_t max_pending_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  struct Job {
    std::function<void()> work, then;
  };
  std::deque<Job> jobs_;
  bool running_job_ = false;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace agdds::dds
