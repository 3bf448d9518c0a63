// Two agdds_record with the same -o: the second refuses at once (exit 1, naming the holder) and
// the first one's file stays valid (summary, every sample); once the first has ended the lock is
// gone and the file can be recorded again. Before the lock the second truncated and interleaved
// writes into the first one's file ("summary CRC mismatch").

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>

#include "agdds/dds/time.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

TEST(RecorderLock, ASecondRecorderOnTheSameFileRefusesAndTheFirstFileStaysValid) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("recorder_lock");
  const std::string file = dir + "/same.mcap";
  dds::DdsOptions opts;
  opts.domain_id = domain.id();
  dds::Node node("contract_test", opts);
  dds::Writer<msg::BenchSample> ping(node, dds::topics::bench_ping());

  testing::ServiceProcess first(AGDDS_BIN_AGDDS_RECORD, "recorder_first", domain.id(), {"-o", file, "--include", "ag/bench/ping"});
  ASSERT_TRUE(testing::wait_for_log(first.child(), "recorder: recording", Millis(20000))) << first.log_tail();
  ASSERT_TRUE(ping.wait_for_readers(1, Millis(20000))) << first.log_tail();
  ASSERT_TRUE(testing::wait_for_log(first.child(), "matched 1 writer", Millis(20000))) << first.log_tail();

  {
    testing::ServiceProcess second(AGDDS_BIN_AGDDS_RECORD, "recorder_second", domain.id(),
                                   {"-o", file, "--include", "ag/bench/ping"});
    const auto rc = second.child().wait(Millis(10000));
    ASSERT_TRUE(rc.has_value()) << "the second recorder kept running:\n" << second.log_tail();
    EXPECT_EQ(*rc, 1) << second.log_tail();
    EXPECT_NE(second.log_tail().find("is being written by another agdds_record"), std::string::npos) << second.log_tail();
  }

  constexpr int kSamples = 20;
  for (int i = 1; i <= kSamples; ++i) {
    msg::BenchSample s;
    s.seq(static_cast<uint64_t>(i));
    s.payload().resize(1000);
    ASSERT_TRUE(ping.write(s));
    std::this_thread::sleep_for(Millis(10));
  }
  ASSERT_TRUE(ping.wait_for_acknowledgments(Millis(5000)));
  first.child().signal(SIGINT);
  const auto rc = first.child().wait(Millis(15000));
  ASSERT_TRUE(rc.has_value()) << first.log_tail();
  EXPECT_EQ(*rc, 0) << first.log_tail();

  const mcap::Reader reader(file);
  EXPECT_TRUE(reader.has_summary()) << reader.recovery_note();
  int messages = 0;
  reader.for_each_message([&](const mcap::Message&) { ++messages; });
  EXPECT_EQ(messages, kSamples);
  EXPECT_FALSE(std::filesystem::exists(file + ".lock")) << "the lock file is removed by its owner";

  // The lock ended with its owner: the same -o can be recorded again.
  testing::ServiceProcess again(AGDDS_BIN_AGDDS_RECORD, "recorder_again", domain.id(), {"-o", file, "--include", "ag/bench/ping"});
  ASSERT_TRUE(testing::wait_for_log(again.child(), "recorder: recording", Millis(20000))) << again.log_tail();
  again.child().signal(SIGINT);
  const auto rc_again = again.child().wait(Millis(15000));
  ASSERT_TRUE(rc_again.has_value());
  EXPECT_EQ(*rc_again, 0) << again.log_tail();
}

}  // namespace
}  // namespace agdds
