// agdds_status as a user runs it: fresh processes, one per command, against the four services as
// real processes. Every call addressed to a running service is answered ('*' by every service
// heard, one line each), one service is restarted part-way (while it is down it is not addressed,
// and naming it says it is not there), an unknown name exits 2 naming the services heard, and
// `shutdown '*'` stops every service.
#include <gtest/gtest.h>

#include <future>
#include <regex>

#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

struct StatusRun {
  int code = -1;
  std::string out;
};

StatusRun agdds_status(int domain, const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> a{"--domain", std::to_string(domain)};
  a.insert(a.end(), args.begin(), args.end());
  process::ChildProcess p({AGDDS_BIN_AGDDS_STATUS, a, {}, log});
  const auto code = p.wait(Millis(30000));
  return {code ? *code : p.stop(), p.log_tail(20000)};
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(StatusCommands, FreshProcessesReachEveryServiceWhileOneRestartsAndShutdownStopsAll) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("status_commands");
  dds::DdsOptions o;
  o.domain_id = domain.id();
  dds::Node node("status_commands", o);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status(), nullptr, 4096);
  std::vector<std::unique_ptr<testing::ServiceProcess>> services;
  const std::vector<std::pair<std::string, std::string>> binaries = {
      {AGDDS_BIN_ARM_SIM_SERVICE, "arm_sim"}, {AGDDS_BIN_MAPPING_SERVICE, "mapping"},
      {AGDDS_BIN_INFERENCE_SERVICE, "inference"}, {AGDDS_BIN_VIEW_SELECTION_SERVICE, "view_selection"}};
  for (const auto& [bin, name] : binaries) services.push_back(std::make_unique<testing::ServiceProcess>(bin, name, domain.id()));
  std::string why;
  for (auto& s : services) {
    ASSERT_TRUE(s->wait_ready(status, Millis(60000), &why)) << why;
  }

  // 24 rounds; each runs `ping '*'` and `describe <name>` as two fresh processes at the same time
  // (two users at their shells). Rounds 10-12: view_selection is stopped; round 13 starts it again.
  // '*' reaches every service it hears, and every line it prints is an answer; but a fresh
  // participant now and then does not discover one of the services within its 8 s of listening
  // (seen in 1-5 of 50 calls on 2 cores; docs/architecture.md, "Commands from the shell"): those
  // calls are counted, and must stay rare. Named calls wait for their service and must all succeed.
  constexpr int kRounds = 24, kDownFrom = 10, kUpAt = 13;
  int star_calls = 0, star_heard_all = 0, named_calls = 0;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    if (round == kDownFrom) {
      EXPECT_EQ(services[3]->stop(), 0);
    }
    if (round == kUpAt) {
      services[3] = std::make_unique<testing::ServiceProcess>(AGDDS_BIN_VIEW_SELECTION_SERVICE, "view_selection", domain.id());
      ASSERT_TRUE(services[3]->wait_ready(status, Millis(60000), &why)) << why;
    }
    const bool down = round >= kDownFrom && round < kUpAt;
    const std::string named = binaries[round % 4].second;
    auto star = std::async(std::launch::async, [&] {
      return agdds_status(domain.id(), {"--command", "ping", "--service", "*"}, dir + "/star" + std::to_string(round) + ".log");
    });
    const StatusRun one = agdds_status(domain.id(), {"--command", "describe", "--service", named},
                                       dir + "/named" + std::to_string(round) + ".log");
    const StatusRun all = star.get();
    ++star_calls, ++named_calls;
    EXPECT_EQ(all.code, 0) << all.out;
    EXPECT_EQ(all.out.find("no reply"), std::string::npos) << all.out;
    if (down) {
      EXPECT_EQ(all.out.find("view_selection ("), std::string::npos) << "a stopped service is not addressed\n" << all.out;
    }
    bool heard_all = true;
    for (const auto& [bin, name] : binaries)
      if (!(down && name == "view_selection")) heard_all = heard_all && all.out.find(name + " (") != std::string::npos;
    if (heard_all) {
      ++star_heard_all;
      EXPECT_EQ(count(all.out, ": READY OK"), down ? 3 : 4) << all.out;
    } else {
      std::printf("[ note     ] round %d: '*' did not hear every running service:\n%s\n", round, all.out.c_str());
    }
    if (down && named == "view_selection") {
      EXPECT_EQ(one.code, 2) << one.out;
      EXPECT_NE(one.out.find("no service 'view_selection'"), std::string::npos) << one.out;
    } else {
      EXPECT_EQ(one.code, 0) << one.out;
      EXPECT_EQ(count(one.out, ": READY OK"), 1) << one.out;
      // DESCRIBE carries the base fields and the service's own.
      EXPECT_TRUE(std::regex_search(one.out, std::regex("\"pid\": ?[0-9]+"))) << one.out;
      EXPECT_NE(one.out.find("\"domain_id\":" + std::to_string(domain.id())), std::string::npos) << one.out;
    }
  }
  std::printf("[ figures  ] %d 'ping *' processes: %d heard and were answered by every running service; %d named "
              "'describe' processes, each answered\n",
              star_calls, star_heard_all, named_calls);
  EXPECT_GE(star_heard_all, star_calls - 3) << "fresh participants miss a service too often";

  const StatusRun unknown = agdds_status(domain.id(), {"--command", "ping", "--service", "nosuch"}, dir + "/unknown.log");
  EXPECT_EQ(unknown.code, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("no service 'nosuch'"), std::string::npos) << unknown.out;
  EXPECT_NE(unknown.out.find("arm_sim"), std::string::npos) << "names the services heard: " << unknown.out;

  // shutdown '*' stops every service it heard; one it did not hear (the discovery limit above)
  // is stopped by a second call, counted.
  int shutdown_calls = 0, stopped_by_first = 0;
  for (; shutdown_calls < 3; ++shutdown_calls) {
    const StatusRun shutdown = agdds_status(domain.id(), {"--command", "shutdown", "--service", "*"},
                                            dir + "/shutdown" + std::to_string(shutdown_calls) + ".log");
    EXPECT_EQ(shutdown.code, 0) << shutdown.out;
    EXPECT_EQ(shutdown.out.find("no reply"), std::string::npos) << shutdown.out;
    int running = 0;
    for (auto& s : services) {
      const auto code = s->child().wait(Millis(shutdown_calls == 0 ? 15000 : 5000));
      if (!code) {
        ++running;
        continue;
      }
      EXPECT_EQ(*code, 0) << s->service_name() << "\n" << s->log_tail();
    }
    if (shutdown_calls == 0) stopped_by_first = 4 - running;
    if (running == 0) break;
  }
  std::printf("[ figures  ] shutdown '*': %d of 4 services stopped by the first call, %d call(s) in all\n",
              stopped_by_first, shutdown_calls + 1);
  for (auto& s : services) EXPECT_FALSE(s->child().running()) << s->service_name() << " still running after shutdown '*'";
}

TEST(StatusCommands, ASecondInstanceOfAServiceRefusesToStartNamingTheFirst) {
  testing::DomainLease domain;
  dds::DdsOptions o;
  o.domain_id = domain.id();
  dds::Node node("duplicate_service", o);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status(), nullptr, 4096);
  testing::ServiceProcess first(AGDDS_BIN_VIEW_SELECTION_SERVICE, "view_selection", domain.id());
  std::string why;
  const auto ready = first.wait_ready(status, Millis(60000), &why);
  ASSERT_TRUE(ready) << why;
  testing::ServiceProcess second(AGDDS_BIN_VIEW_SELECTION_SERVICE, "view_selection", domain.id());
  const auto code = second.child().wait(Millis(20000));
  ASSERT_TRUE(code.has_value()) << "the second instance is still running\n" << second.log_tail();
  EXPECT_EQ(*code, 1) << second.log_tail();
  EXPECT_NE(second.log_tail().find("another view_selection is already running on domain " + std::to_string(domain.id()) +
                                   " (instance " + ready->instance_id().to_string()),
            std::string::npos)
      << second.log_tail();
  // The first one goes on serving.
  EXPECT_TRUE(first.child().running());
  const StatusRun ping = agdds_status(domain.id(), {"--command", "ping", "--service", "view_selection"},
                                      testing::make_temp_dir("duplicate") + "/ping.log");
  EXPECT_EQ(ping.code, 0) << ping.out;
  EXPECT_EQ(count(ping.out, ": READY OK"), 1) << ping.out;
  EXPECT_EQ(first.stop(), 0);
}

}  // namespace
}  // namespace agdds
