// The service kit's worker: latest input wins, a superseding input cancels the running job,
// stop() cancels and joins, exceptions reach the failure hook and the worker goes on.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <mutex>
#include <vector>

#include "agdds/dds/latest_input_worker.hpp"

namespace agdds::dds {
namespace {

struct Gate {
  std::promise<void> p;
  std::shared_future<void> f = p.get_future().share();
};

TEST(LatestInputWorker, GivenInputsWhileAJobRunsThenOnlyTheLatestRunsNext) {
  Gate started, release;
  std::mutex m;
  std::vector<int> ran;
  LatestInputWorker<int> w(
      [&](const int& x, const std::atomic<bool>&) {
        if (x == 1) {
          started.p.set_value();
          release.f.wait();
        }
        std::lock_guard<std::mutex> l(m);
        ran.push_back(x);
      },
      [](const int&, const int&) { return false; });  // nothing supersedes: inputs only queue
  w.submit(1);
  started.f.wait();
  w.submit(2);
  w.submit(3);  // replaces 2
  release.p.set_value();
  w.wait_idle();
  EXPECT_EQ(ran, (std::vector<int>{1, 3}));
}

TEST(LatestInputWorker, GivenASupersedingInputThenTheRunningJobSeesCancellation) {
  Gate started;
  std::atomic<bool> saw_cancel{false};
  std::vector<int> ran;
  LatestInputWorker<int> w([&](const int& x, const std::atomic<bool>& cancelled) {
    if (x == 1) {
      started.p.set_value();
      while (!cancelled) std::this_thread::yield();
      saw_cancel = true;
    }
    ran.push_back(x);
  });
  w.submit(1);
  started.f.wait();
  w.submit(2);  // no predicate: every newer input supersedes
  w.wait_idle();
  EXPECT_TRUE(saw_cancel);
  EXPECT_EQ(ran, (std::vector<int>{1, 2}));
}

TEST(LatestInputWorker, GivenStopWhileAJobRunsThenItIsCancelledAndTheWaitingInputDropped) {
  Gate started;
  std::atomic<int> runs{0};
  auto w = std::make_unique<LatestInputWorker<int>>([&](const int&, const std::atomic<bool>& cancelled) {
    if (runs++ == 0) started.p.set_value();
    while (!cancelled) std::this_thread::yield();
  });
  w->submit(1);
  started.f.wait();
  w->submit(2);
  w->stop();
  EXPECT_EQ(runs, 1);
  w->submit(3);  // ignored after stop
  w.reset();
  EXPECT_EQ(runs, 1);
}

TEST(LatestInputWorker, GivenAJobThatThrowsThenTheHooksSayItAndTheNextJobRuns) {
  std::vector<std::string> log;
  std::mutex m;
  LatestInputWorker<int>::Hooks hooks{[&] { std::lock_guard<std::mutex> l(m); log.push_back("started"); },
                                      [&] { std::lock_guard<std::mutex> l(m); log.push_back("finished"); },
                                      [&](const std::string& what) { std::lock_guard<std::mutex> l(m); log.push_back("failed: " + what); }};
  LatestInputWorker<int> w(
      [&](const int& x, const std::atomic<bool>&) {
        if (x == 1) throw std::logic_error("broken");
      },
      nullptr, hooks);
  w.submit(1);
  w.wait_idle();
  w.submit(2);
  w.wait_idle();
  EXPECT_EQ(log, (std::vector<std::string>{"started", "failed: broken", "finished", "started", "finished"}));
}

}  // namespace
}  // namespace agdds::dds
