#include "agdds/splat/thread_pool.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace agdds::splat {
namespace {

TEST(ThreadPool, EveryTaskRunsExactlyOnceOnAValidThreadSlot) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.thread_count(), threads);
    for (int round = 0; round < 50; ++round) {
      std::vector<int> hits(257, 0);
      std::vector<int> bad_slot(257, 0);
      pool.parallel_for(257, [&](int task, int thread) {
        ++hits[task];  // each task index is written by one thread only
        bad_slot[task] = thread < 0 || thread >= threads;
      });
      for (int t = 0; t < 257; ++t) {
        ASSERT_EQ(hits[t], 1) << "threads " << threads << " task " << t;
        ASSERT_EQ(bad_slot[t], 0);
      }
    }
  }
}

TEST(ThreadPool, ZeroTasksReturnsAtOnceAndZeroThreadsIsRejected) {
  ThreadPool pool(2);
  int calls = 0;
  pool.parallel_for(0, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::splat
