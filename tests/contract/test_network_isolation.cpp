// The network rule: no participant of ours sends anything off loopback.
//  1. With services running and talking on this host, tcpdump on every external interface sees
//     no DDS packet (no multicast, nothing in the domain's port range).
//  2. In a pair of network namespaces this test creates (veth between them), a service with our
//     built-in profile sends nothing over the veth, while the same binary with Fast DDS's default
//     settings does: this proves the capture would have seen a leak.
// Needs root, tcpdump and iproute2 (tools/install-deps.sh installs them); skipped otherwise.

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

std::string run_capture(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen((cmd + " 2>&1").c_str(), "r")) {
    char buf[512];
    while (fgets(buf, sizeof(buf), p)) out += buf;
    pclose(p);
  }
  return out;
}

bool have(const std::string& tool) { return run_capture("command -v " + tool).find('/') != std::string::npos; }

// Interfaces that are up, except loopback: where a leak would show.
std::vector<std::string> external_interfaces() {
  std::vector<std::string> out;
  std::istringstream in(run_capture("ip -o link show up"));
  std::string line;
  const std::regex re(R"(^\d+:\s+([^:@\s]+))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, re) && m[1] != "lo") out.push_back(m[1]);
  }
  return out;
}

// The UDP ports a domain uses (7400 + 250 * domain + offsets) and any multicast.
std::string dds_filter(int domain) {
  const int lo = 7400 + 250 * domain;
  return "udp and (dst net 224.0.0.0/4 or portrange " + std::to_string(lo) + "-" + std::to_string(lo + 249) + ")";
}

// tcpdump on one interface (optionally inside a namespace), counting matching packets.
class Capture {
 public:
  Capture(const std::string& iface, const std::string& filter, const std::string& netns = "") {
    process::ChildSpec spec;
    if (netns.empty()) {
      spec.executable = "tcpdump";
    } else {
      spec.executable = "ip";
      spec.args = {"netns", "exec", netns, "tcpdump"};
    }
    for (const char* a : {"-i", iface.c_str(), "-n", "-l", "-p", "-U"}) spec.args.push_back(a);
    spec.args.push_back(filter);
    spec.log_file = testing::make_temp_dir("tcpdump") + "/" + iface + ".log";
    child_ = std::make_unique<process::ChildProcess>(spec);
    // Wait for "listening on" so nothing sent afterwards is missed.
    for (int i = 0; i < 100 && child_->log_tail().find("listening on") == std::string::npos; ++i)
      std::this_thread::sleep_for(Millis(50));
  }
  /// Stops the capture and returns the packets its filter matched, or -1 when tcpdump did not
  /// report. "received by filter", not "captured": tcpdump reads the kernel's buffer in blocks
  /// (about once a second), so packets of the last second may be matched but never printed.
  int stop_and_count() {
    child_->signal(SIGINT);
    child_->wait(Millis(5000));
    log_ = child_->log_tail(100000);
    std::smatch m;
    if (std::regex_search(log_, m, std::regex(R"((\d+) packets? received by filter)"))) return std::stoi(m[1]);
    if (std::regex_search(log_, m, std::regex(R"((\d+) packets? captured)"))) return std::stoi(m[1]);
    return -1;
  }
  const std::string& log() const { return log_; }

 private:
  std::unique_ptr<process::ChildProcess> child_;
  std::string log_;
};

class NetworkIsolation : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root for packet capture and network namespaces";
    if (!have("tcpdump") || !have("ip")) GTEST_SKIP() << "needs tcpdump and iproute2 (tools/install-deps.sh)";
  }
  testing::DomainLease domain_;
};

TEST_F(NetworkIsolation, ServicesOnThisHostSendNothingOutOfExternalInterfaces) {
  const auto ifaces = external_interfaces();
  if (ifaces.empty()) GTEST_SKIP() << "no external interface is up: nothing could leak";
  std::vector<std::unique_ptr<Capture>> captures;
  for (const auto& i : ifaces) captures.push_back(std::make_unique<Capture>(i, dds_filter(domain_.id())));

  {
    dds::DdsOptions opts;
    opts.domain_id = domain_.id();
    dds::Node node("isolation_test", opts);
    dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status());
    testing::ServiceProcess a(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain_.id(), {"echo"});
    testing::ServiceProcess b(AGDDS_BIN_DDS_BENCH, "dds_bench_echo_b", domain_.id(), {"echo", "--name", "dds_bench_echo_b"});
    std::string why;
    ASSERT_TRUE(a.wait_ready(status, Millis(20000), &why)) << why;
    ASSERT_TRUE(b.wait_ready(status, Millis(20000), &why)) << why;
    // Real traffic: large samples to both responders, and their echoes back.
    dds::Writer<msg::BenchSample> ping(node, dds::topics::bench_ping());
    dds::Reader<msg::BenchEcho> echo(node, dds::topics::bench_echo());
    ASSERT_TRUE(ping.wait_for_readers(2, Millis(10000)));
    ASSERT_TRUE(echo.wait_for_writers(2, Millis(10000)));
    // This writer seeing a responder's reader is not the reader seeing this writer: until it does,
    // it drops what arrives, and being volatile it does not ask for it again (19 of 20 echoes,
    // seen under load). So warm-up pings (seq 1000 + k) go until one is echoed by both.
    msg::BenchSample s;
    s.payload().assign(1 << 20, 7);
    bool both_live = false;
    for (int k = 0; k < 50 && !both_live; ++k) {
      s.seq(1000 + k);
      ping.write(s);
      int heard = 0;
      while (auto e = echo.take(Millis(200)))
        if (e->seq() == s.seq()) ++heard;
      both_live = heard == 2;
    }
    ASSERT_TRUE(both_live) << "the responders did not both echo a warm-up ping within 50 tries";
    for (int i = 0; i < 10; ++i) {
      s.seq(i + 1);
      ping.write(s);
      std::this_thread::sleep_for(Millis(100));
    }
    int echoes = 0;
    while (auto e = echo.take(Millis(2000)))
      if (e->seq() <= 10) ++echoes;
    EXPECT_EQ(echoes, 20) << "both responders should echo every sample";
    std::this_thread::sleep_for(Millis(2500));  // cover a discovery announcement period
  }
  for (size_t k = 0; k < captures.size(); ++k) {
    const int n = captures[k]->stop_and_count();
    EXPECT_EQ(n, 0) << "packets on " << ifaces[k] << " (-1: tcpdump gave no count):\n" << captures[k]->log();
  }
}

// Two namespaces joined by a veth pair; removed (with the veth) on destruction.
class NamespacePair {
 public:
  explicit NamespacePair(const std::string& tag) : a_("agdds-a-" + tag), b_("agdds-b-" + tag) {
    const std::string va = "aga" + tag, vb = "agb" + tag;
    const std::vector<std::string> cmds = {
        "ip netns add " + a_, "ip netns add " + b_, "ip link add " + va + " type veth peer name " + vb,
        "ip link set " + va + " netns " + a_, "ip link set " + vb + " netns " + b_,
        "ip -n " + a_ + " addr add 10.213.7.1/24 dev " + va, "ip -n " + b_ + " addr add 10.213.7.2/24 dev " + vb,
        "ip -n " + a_ + " link set lo up", "ip -n " + b_ + " link set lo up",
        "ip -n " + a_ + " link set " + va + " up", "ip -n " + b_ + " link set " + vb + " up",
        "ip -n " + a_ + " route add 224.0.0.0/4 dev " + va};
    for (const auto& c : cmds) {
      const std::string out = run_capture(c + "; echo rc=$?");
      if (out.find("rc=0") == std::string::npos) {
        error_ = c + ": " + out;
        return;
      }
    }
    veth_b_ = vb;
  }
  ~NamespacePair() {
    run_capture("ip netns del " + a_);
    run_capture("ip netns del " + b_);
  }
  const std::string& error() const { return error_; }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }
  const std::string& veth_b() const { return veth_b_; }

 private:
  std::string a_, b_, veth_b_, error_;
};

// Runs `dds_bench echo` inside namespace A for a few seconds and counts what reaches B.
int packets_reaching_peer(const NamespacePair& ns, int domain, const std::vector<std::string>& extra,
                          std::string* log) {
  Capture cap(ns.veth_b(), dds_filter(domain), ns.b());
  process::ChildSpec spec;
  spec.executable = "ip";
  spec.args = {"netns", "exec", ns.a(), AGDDS_BIN_DDS_BENCH, "--domain", std::to_string(domain)};
  spec.args.insert(spec.args.end(), extra.begin(), extra.end());
  spec.args.push_back("echo");
  spec.log_file = testing::make_temp_dir("netns-echo") + "/echo.log";
  {
    process::ChildProcess echo(spec);
    std::this_thread::sleep_for(Millis(4000));
    EXPECT_TRUE(echo.running()) << echo.log_tail();
  }
  const int n = cap.stop_and_count();
  *log = cap.log();
  return n;
}

TEST_F(NetworkIsolation, LoopbackProfileSendsNothingOverAVethWhereDefaultSettingsDo) {
  NamespacePair ns(std::to_string(getpid() % 100000));
  if (!ns.error().empty()) GTEST_SKIP() << "cannot create network namespaces here: " << ns.error();

  std::string log;
  const int ours = packets_reaching_peer(ns, domain_.id(), {}, &log);
  EXPECT_EQ(ours, 0) << "our built-in profile leaked onto the veth:\n" << log;

  // Positive control: Fast DDS defaults (built-in transports, multicast discovery), confined to
  // the namespaces this test owns.
  const std::string dir = testing::make_temp_dir("default-profile");
  const std::string file = dir + "/fastdds_defaults.xml";
  std::ofstream(file) << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                         "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
                         "<participant profile_name=\"agdds_participant\"><rtps><name>defaults</name></rtps>"
                         "</participant></profiles></dds>\n";
  const int defaults = packets_reaching_peer(ns, domain_.id(), {"--dds-profile", file}, &log);
  EXPECT_GT(defaults, 0) << "the capture saw nothing even from default settings, so it proves nothing:\n" << log;
}

}  // namespace
}  // namespace agdds
