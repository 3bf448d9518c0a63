// HoldQueue: samples held until their context arrives, released in arrival order, refused after
// the hold time on the queue's own thread, never beyond the capacity.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "agdds/dds/hold_queue.hpp"

namespace agdds::dds {
namespace {

using namespace std::chrono_literals;

struct Expired {
  std::mutex mutex;
  std::vector<std::string> samples;
  std::vector<std::thread::id> threads;
  std::vector<std::string> get() {
    std::lock_guard<std::mutex> lock(mutex);
    return samples;
  }
};

TEST(HoldQueue, TakeIfReleasesMatchingSamplesInArrivalOrderAndKeepsTheRest) {
  Expired expired;
  HoldQueue<std::string> q(10s, 8, [&](std::string s) {
    std::lock_guard<std::mutex> lock(expired.mutex);
    expired.samples.push_back(s);
  });
  EXPECT_TRUE(q.hold("ep2/view1"));
  EXPECT_TRUE(q.hold("ep3/view1"));
  EXPECT_TRUE(q.hold("ep2/view2"));
  const std::vector<std::string> ep2 = q.take_if([](const std::string& s) { return s.rfind("ep2/", 0) == 0; });
  EXPECT_EQ(ep2, (std::vector<std::string>{"ep2/view1", "ep2/view2"}));
  EXPECT_EQ(q.size(), 1u);
  EXPECT_TRUE(q.take_if([](const std::string& s) { return s.rfind("ep4/", 0) == 0; }).empty());
  EXPECT_EQ(q.size(), 1u);
  EXPECT_TRUE(expired.get().empty()) << "nothing is due within 10 s";
}

TEST(HoldQueue, ASampleHeldTooLongGoesToOnExpiredOnTheQueuesThreadOldestFirst) {
  Expired expired;
  {
    HoldQueue<std::string> q(150ms, 8, [&](std::string s) {
      std::lock_guard<std::mutex> lock(expired.mutex);
      expired.samples.push_back(s);
      expired.threads.push_back(std::this_thread::get_id());
    });
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(q.hold("a"));
    std::this_thread::sleep_for(50ms);
    ASSERT_TRUE(q.hold("b"));
    while (expired.get().size() < 2 && std::chrono::steady_clock::now() - t0 < 5s) std::this_thread::sleep_for(5ms);
    const auto waited = std::chrono::steady_clock::now() - t0;
    EXPECT_EQ(expired.get(), (std::vector<std::string>{"a", "b"}));
    EXPECT_GE(waited, 200ms) << "b was held its whole 150 ms";
    EXPECT_EQ(q.size(), 0u);
    // Taking after expiry finds nothing: a sample is either released or refused, never both.
    EXPECT_TRUE(q.take_if([](const std::string&) { return true; }).empty());
  }
  ASSERT_EQ(expired.threads.size(), 2u);
  EXPECT_NE(expired.threads[0], std::this_thread::get_id());
}

TEST(HoldQueue, RefusesBeyondCapacityAndDropsWhatIsHeldAtDestruction) {
  std::atomic<int> expired{0};
  {
    HoldQueue<int> q(10s, 2, [&](int) { ++expired; });
    EXPECT_TRUE(q.hold(1));
    EXPECT_TRUE(q.hold(2));
    EXPECT_FALSE(q.hold(3)) << "full: the caller refuses the sample at once";
    EXPECT_EQ(q.size(), 2u);
    EXPECT_EQ(q.take_if([](int v) { return v == 1; }), std::vector<int>{1});
    EXPECT_TRUE(q.hold(3)) << "room again";
  }
  EXPECT_EQ(expired.load(), 0) << "the destructor drops held samples without refusing them";
}

}  // namespace
}  // namespace agdds::dds
