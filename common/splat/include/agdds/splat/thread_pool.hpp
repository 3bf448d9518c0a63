#pragma once
// A small fixed-size pool for data-parallel loops (tiles, Gaussians). The calling thread takes
// part, so a pool of n threads starts n - 1 workers. Dispatch does not allocate, which keeps the
// training loop allocation-free.

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace agdds::splat {

class ThreadPool {
 public:
  /// Precondition: thread_count >= 1.
  explicit ThreadPool(int thread_count);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int thread_count() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls task(task_index, thread_index) once for every task_index in [0, task_count), spread
  /// over the threads by an atomic counter (tasks of uneven cost balance themselves), and returns
  /// when all have finished. thread_index is in [0, thread_count()) and names a thread-private
  /// slot. Not reentrant: a task must not call parallel_for on the same pool.
  template <typename Task>
  void parallel_for(int task_count, Task&& task) {
    if (task_count <= 0) return;
    auto trampoline = [](void* ctx, int task_index, int thread_index) {
      (*static_cast<std::remove_reference_t<Task>*>(ctx))(task_index, thread_index);
    };
    run(task_count, &task, trampoline);
  }

  /// Calls block(begin, end) for thread_count() contiguous blocks that cover [0, count) in order
  /// (one parallel_for task each). For memory-bound passes over image rows: a thread then reads
  /// back mostly what it wrote itself, where rows handed out one at a time bounce between cores.
  template <typename Block>
  void parallel_for_blocks(int count, Block&& block) {
    const int parts = thread_count();
    parallel_for(parts, [&](int part, int) {
      block(static_cast<int>(static_cast<long long>(count) * part / parts),
            static_cast<int>(static_cast<long long>(count) * (part + 1) / parts));
    });
  }

 private:
  using TaskFn = void (*)(void*, int, int);
  void run(int task_count, void* ctx, TaskFn fn);
  void work_loop(int thread_index);
  void drain(int thread_index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  unsigned long generation_ = 0;  // bumped once per parallel_for; workers wake on change
  int busy_workers_ = 0;
  bool stopping_ = false;
  void* ctx_ = nullptr;
  TaskFn fn_ = nullptr;
  int task_count_ = 0;
  std::atomic<int> next_task_{0};
};

}  // namespace agdds::splat
