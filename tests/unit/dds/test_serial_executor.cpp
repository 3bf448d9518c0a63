#include <gtest/gtest.h>

#include <atomic>
#include <future>

#include "agdds/dds/serial_executor.hpp"

namespace agdds::dds {
namespace {

TEST(SerialExecutor, WithoutPendingSlotsRefusesAJobWhileOneRuns) {
  SerialExecutor ex(0);
  std::promise<void> release;
  auto gate = release.get_future().share();
  std::atomic<int> ran{0};
  ASSERT_TRUE(ex.try_submit([&, gate] { gate.wait(); ++ran; }));
  // Wait until the first job has started.
  while (!ex.busy()) std::this_thread::yield();
  EXPECT_FALSE(ex.try_submit([&] { ++ran; }));
  release.set_value();
  ex.drain();
  EXPECT_EQ(ran, 1);
  EXPECT_TRUE(ex.try_submit([&] { ++ran; }));
  ex.drain();
  EXPECT_EQ(ran, 2);
}

TEST(SerialExecutor, RunsQueuedJobsInOrderOneAtATime) {
  SerialExecutor ex(10);
  std::vector<int> order;
  std::atomic<int> concurrent{0}, max_concurrent{0};
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(ex.try_submit([&, i] {
      const int c = ++concurrent;
      max_concurrent = std::max(max_concurrent.load(), c);
      order.push_back(i);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      --concurrent;
    }));
  }
  ex.drain();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(max_concurrent, 1);
}

TEST(SerialExecutor, AThrowingJobDoesNotKillTheWorker) {
  SerialExecutor ex(4);
  std::atomic<bool> after{false};
  ASSERT_TRUE(ex.try_submit([] { throw std::runtime_error("boom"); }));
  ASSERT_TRUE(ex.try_submit([&] { after = true; }));
  ex.drain();
  EXPECT_TRUE(after);
}

TEST(SerialExecutor, RefusesAfterStop) {
  SerialExecutor ex(4);
  ex.stop();
  EXPECT_FALSE(ex.try_submit([] {}));
}

}  // namespace
}  // namespace agdds::dds
