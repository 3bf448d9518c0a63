// Contract of the service skeleton (common/dds ServiceRuntime), with `dds_bench echo` as the
// service: status heartbeats, lifecycle commands with request/reply correlation, 2 MB samples
// across processes, clean exit on SIGTERM and on SHUTDOWN with no shared memory left behind.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <future>
#include <nlohmann/json.hpp>

#include "agdds/dds/request_reply.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;
using CommandClient = dds::Client<msg::ServiceCommandRequest, msg::ServiceCommandReply>;

msg::ServiceCommandRequest command(const std::string& service, msg::ServiceCommandKind kind) {
  msg::ServiceCommandRequest r;
  r.service_name(service);
  r.command(kind);
  return r;
}

class ServiceRuntimeContract : public ::testing::Test {
 protected:
  void SetUp() override {
    shm_before_ = testing::shm_entries();
    dds::DdsOptions opts;
    opts.domain_id = domain_.id();
    node_ = std::make_unique<dds::Node>("contract_test", opts);
    status_ = std::make_unique<dds::Reader<msg::ServiceStatus>>(*node_, dds::topics::service_status());
    service_ = std::make_unique<testing::ServiceProcess>(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain_.id(),
                                                         std::vector<std::string>{"echo"});
    std::string why;
    ready_ = service_->wait_ready(*status_, Millis(20000), &why);
    ASSERT_TRUE(ready_) << why;
  }

  testing::DomainLease domain_;
  std::set<std::string> shm_before_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Reader<msg::ServiceStatus>> status_;
  std::unique_ptr<testing::ServiceProcess> service_;
  std::optional<msg::ServiceStatus> ready_;
};

TEST_F(ServiceRuntimeContract, PublishesHeartbeatsWithIncreasingSequence) {
  EXPECT_EQ(ready_->instance_id().to_string().substr(ready_->instance_id().to_string().find(':') + 1),
            std::to_string(service_->child().pid()));
  const uint64_t first = ready_->heartbeat_seq();
  auto later = status_->wait_for(
      [&](const msg::ServiceStatus& s) { return s.heartbeat_seq() >= first + 2; }, Millis(5000));
  ASSERT_TRUE(later) << "no further heartbeats within 5 s";
  EXPECT_EQ(later->state(), msg::SERVICE_READY);
  EXPECT_GT(later->uptime_s(), ready_->uptime_s());
}

TEST_F(ServiceRuntimeContract, PingRepliesEchoClientAndRequestIdsForConcurrentClients) {
  CommandClient a(*node_, dds::topics::service_command_request(), dds::topics::service_command_reply());
  dds::Node other_node("contract_test_b", [&] { dds::DdsOptions o; o.domain_id = domain_.id(); return o; }());
  CommandClient b(other_node, dds::topics::service_command_request(), dds::topics::service_command_reply());
  ASSERT_TRUE(a.wait_for_server(Millis(10000)));
  ASSERT_TRUE(b.wait_for_server(Millis(10000)));
  // Several calls in flight from two participants at once: each must get its own reply.
  std::vector<std::future<dds::CallResult<msg::ServiceCommandReply>>> fa, fb;
  for (int i = 0; i < 5; ++i) {
    fa.push_back(std::async(std::launch::async, [&] { return a.call(command("dds_bench_echo", msg::COMMAND_PING), Millis(5000)); }));
    fb.push_back(std::async(std::launch::async, [&] { return b.call(command("*", msg::COMMAND_PING), Millis(5000)); }));
  }
  std::set<uint64_t> ids_a, ids_b;
  for (auto& f : fa) {
    auto r = f.get();
    ASSERT_TRUE(r) << r.error;
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(r.reply->reply().client_id(), node_->client_id());
    EXPECT_EQ(r.reply->service_name(), "dds_bench_echo");
    ids_a.insert(r.reply->reply().request_id());
  }
  for (auto& f : fb) {
    auto r = f.get();
    ASSERT_TRUE(r) << r.error;
    EXPECT_EQ(r.reply->reply().client_id(), other_node.client_id());
    ids_b.insert(r.reply->reply().request_id());
  }
  EXPECT_EQ(ids_a.size(), 5u);
  EXPECT_EQ(ids_b.size(), 5u);
}

TEST_F(ServiceRuntimeContract, DescribeReportsDomainAndLoopbackProfile) {
  CommandClient c(*node_, dds::topics::service_command_request(), dds::topics::service_command_reply());
  ASSERT_TRUE(c.wait_for_server(Millis(10000)));
  auto r = c.call(command("dds_bench_echo", msg::COMMAND_DESCRIBE), Millis(5000));
  ASSERT_TRUE(r.ok()) << r.error;
  const auto j = nlohmann::json::parse(r.reply->info().to_string());
  EXPECT_EQ(j.at("domain_id").get<int>(), domain_.id());
  EXPECT_EQ(j.at("pid").get<int>(), service_->child().pid());
  EXPECT_NE(j.at("dds_profile").get<std::string>().find("loopback"), std::string::npos);
}

TEST_F(ServiceRuntimeContract, UnknownCommandGetsInvalidArgumentAndOtherServicesCommandsNoReply) {
  CommandClient c(*node_, dds::topics::service_command_request(), dds::topics::service_command_reply());
  ASSERT_TRUE(c.wait_for_server(Millis(10000)));
  auto bad = c.call(command("dds_bench_echo", static_cast<msg::ServiceCommandKind>(42)), Millis(5000));
  ASSERT_TRUE(bad) << bad.error;
  EXPECT_EQ(bad.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(bad.reply->reply().reason().to_string().find("unknown command"), std::string::npos);
  auto other = c.call(command("mapping", msg::COMMAND_SHUTDOWN), Millis(1500));
  EXPECT_FALSE(other) << "a command for another service must not be answered";
  EXPECT_TRUE(service_->child().running()) << "a SHUTDOWN for another service must not stop this one";
  // The service is still healthy afterwards.
  EXPECT_TRUE(c.call(command("dds_bench_echo", msg::COMMAND_PING), Millis(5000)).ok());
}

TEST_F(ServiceRuntimeContract, DeliversTwoMegabyteSamplesAcrossProcessesWithoutLoss) {
  dds::Writer<msg::BenchSample> ping(*node_, dds::topics::bench_ping());
  dds::Reader<msg::BenchEcho> echo(*node_, dds::topics::bench_echo());
  ASSERT_TRUE(ping.wait_for_readers(1, Millis(10000)));
  ASSERT_TRUE(echo.wait_for_writers(1, Millis(10000)));
  msg::BenchSample s;
  s.payload().assign(2 * 1024 * 1024, 0xAB);
  // Paced like RGB-D frames in the system (one per camera move): the next sample goes once the
  // previous one has come back, so the check is about delivery, not about outrunning a reader.
  std::set<uint64_t> seen;
  for (uint64_t i = 1; i <= 20; ++i) {
    s.seq(i);
    s.send_time_ns(dds::monotonic_ns());
    ASSERT_TRUE(ping.write(s));
    auto e = echo.wait_for([&](const msg::BenchEcho& x) { return x.seq() == i; }, Millis(5000));
    ASSERT_TRUE(e) << "sample " << i << " was not echoed within 5 s (" << seen.size() << " so far)";
    EXPECT_EQ(e->payload_bytes(), 2u * 1024 * 1024);
    EXPECT_GE(e->receive_time_ns(), e->send_time_ns());
    seen.insert(e->seq());
  }
  EXPECT_EQ(seen.size(), 20u);
  EXPECT_EQ(*seen.begin(), 1u);
  EXPECT_EQ(*seen.rbegin(), 20u);
}

TEST_F(ServiceRuntimeContract, SigtermStopsCleanlyAnnouncesStoppingAndReleasesSharedMemory) {
  service_->child().signal(SIGTERM);
  auto stopping = status_->wait_for(
      [&](const msg::ServiceStatus& s) {
        return s.pid() == static_cast<uint32_t>(service_->child().pid()) && s.state() == msg::SERVICE_STOPPING;
      },
      Millis(5000));
  EXPECT_TRUE(stopping) << "no STOPPING status before exit";
  auto code = service_->child().wait(Millis(10000));
  ASSERT_TRUE(code) << "did not exit within 10 s after SIGTERM";
  EXPECT_EQ(*code, 0) << service_->log_tail();
  // Our own participant still holds its segments; everything the child created must be gone.
  status_.reset();
  node_.reset();
  const auto left = testing::new_entries(shm_before_, testing::shm_entries());
  EXPECT_TRUE(left.empty()) << "left in /dev/shm: " << ::testing::PrintToString(left);
}

TEST_F(ServiceRuntimeContract, ShutdownCommandIsAnsweredThenTheServiceExits) {
  CommandClient c(*node_, dds::topics::service_command_request(), dds::topics::service_command_reply());
  ASSERT_TRUE(c.wait_for_server(Millis(10000)));
  auto r = c.call(command("dds_bench_echo", msg::COMMAND_SHUTDOWN), Millis(5000));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.reply->state(), msg::SERVICE_STOPPING);
  auto code = service_->child().wait(Millis(10000));
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0);
}

// The other side of the same gap: a fresh client of a server that is already running. Its writer
// matches the server's request reader at once (the node knows the server), before that reader has
// matched the writer back; a request written then must still arrive. Once in CI such a first
// camera move got no reply in 120 s (contract_arm_sim): it went by data-sharing, which loses that
// gap (now off for requests, BuiltinProfile.DataSharingIsOffInTheRequestReplyStateAndStatusClasses),
// and clients also wait until the match is Node::match_settle() old (node.hpp). Each round: a fresh
// client on the test's node, which waits for the server and calls at once.
TEST_F(ServiceRuntimeContract, TheFirstCallOfAFreshClientToARunningServerIsAnswered) {
  constexpr int kRounds = 20;
  int answered = 0;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    CommandClient client(*node_, dds::topics::service_command_request(), dds::topics::service_command_reply());
    ASSERT_TRUE(client.wait_for_server(Millis(10000)));
    const auto r = client.call(command("dds_bench_echo", msg::COMMAND_PING), Millis(3000));
    EXPECT_TRUE(r.ok()) << r.error;
    answered += r.ok();
  }
  std::printf("[ figures  ] %d of %d first calls of fresh clients were answered\n", answered, kRounds);
}

// A call made the moment a server appears is answered, never lost in the gap where the client has
// matched the server but the server's reply writer has not yet matched the client (replies are
// TRANSIENT_LOCAL, deploy/profiles/qos.xml). Each round: a fresh service process and a fresh
// client, which waits for the server and calls at once, without waiting for READY.
TEST(ServiceRuntimeFreshServer, ACallMadeAsSoonAsTheServerIsMatchedIsAnswered) {
  testing::DomainLease domain;
  dds::DdsOptions opts;
  opts.domain_id = domain.id();
  constexpr int kRounds = 6;
  int answered = 0;
  std::vector<double> wait_s;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    testing::ServiceProcess service(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain.id(), {"echo"});
    dds::Node node("fresh_client_" + std::to_string(round), opts);
    CommandClient client(node, dds::topics::service_command_request(), dds::topics::service_command_reply());
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(client.wait_for_server(Millis(20000))) << service.log_tail();
    wait_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const auto r = client.call(command("dds_bench_echo", msg::COMMAND_PING), Millis(5000));
    EXPECT_TRUE(r.ok()) << r.error << "\n" << service.log_tail();
    answered += r.ok();
    EXPECT_EQ(service.stop(), 0);
  }
  std::printf("[ figures  ] %d of %d calls made as soon as a fresh server matched were answered (matched after %.2f-%.2f s)\n",
              answered, kRounds, *std::min_element(wait_s.begin(), wait_s.end()),
              *std::max_element(wait_s.begin(), wait_s.end()));
}

}  // namespace
}  // namespace agdds
