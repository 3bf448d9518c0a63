#include "agdds/testing/contract_harness.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace agdds::testing {

DomainLease::DomainLease() {
  ::mkdir("/tmp/agdds-domains", 0777);
  // Ids 1 .. kMaxDomainId - 1: 0 is left to interactive use, 200 to the benchmark (its default
  // domain, so a test run beside a benchmark never joins it), kMaxDomainId to test_dds (its CMake
  // sets AGDDS_DOMAIN_ID to it).
  constexpr int kLeasable = dds::kMaxDomainId - 1, kBenchmarkDomain = 200;
  const int start = static_cast<int>(getpid() % kLeasable);
  for (int k = 0; k < kLeasable; ++k) {
    const int id = 1 + (start + k) % kLeasable;
    if (id == kBenchmarkDomain) continue;
    const std::string path = "/tmp/agdds-domains/" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain id for the test");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

std::set<std::string> shm_entries() {
  std::set<std::string> out;
  if (DIR* d = opendir("/dev/shm")) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") out.insert(n);
    }
    closedir(d);
  }
  return out;
}

namespace {
// /dev/shm names some live process maps now (from /proc/<pid>/maps).
std::set<std::string> shm_mapped_by_live_processes() {
  std::set<std::string> out;
  DIR* proc = opendir("/proc");
  if (!proc) return out;
  while (dirent* e = readdir(proc)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    std::ifstream maps(std::string("/proc/") + e->d_name + "/maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at == std::string::npos) continue;
      std::string name = line.substr(at + 9);
      if (const auto sp = name.find(' '); sp != std::string::npos) name.resize(sp);  // "(deleted)"
      out.insert(name);
    }
  }
  closedir(proc);
  return out;
}
}  // namespace

std::vector<std::string> new_entries(const std::set<std::string>& before, const std::set<std::string>& after) {
  const std::set<std::string> in_use = shm_mapped_by_live_processes();
  auto used = [&](std::string n) {
    for (const char* suffix : {"_el", "_mutex"})
      if (n.size() > std::strlen(suffix) && n.compare(n.size() - std::strlen(suffix), std::string::npos, suffix) == 0)
        n.resize(n.size() - std::strlen(suffix));
    return in_use.count(n) > 0;
  };
  std::vector<std::string> out;
  for (const auto& n : after)
    if (!before.count(n) && !used(n)) out.push_back(n);
  return out;
}

int launched_pid(const std::string& log, const std::string& service) {
  const std::regex ready("\\[launch\\] " + service + " +(?:READY|restarted) +pid +([0-9]+)");
  int pid = -1;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), ready); it != std::sregex_iterator(); ++it)
    pid = std::stoi((*it)[1]);  // the latest start
  return pid;
}

std::string make_temp_dir(const std::string& prefix) {
  std::string tmpl = "/tmp/agdds-" + prefix + "-XXXXXX";
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
  return tmpl;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool wait_for_log(const process::ChildProcess& child, const std::string& text, dds::Millis timeout) {
  return dds::poll_until([&] { return read_text(child.log_file()).find(text) != std::string::npos; }, timeout);
}

ServiceProcess::ServiceProcess(const std::string& executable, const std::string& service_name, int domain,
                               std::vector<std::string> extra_args, std::map<std::string, std::string> env)
    : service_name_(service_name) {
  process::ChildSpec spec;
  spec.executable = executable;
  spec.args = {"--domain", std::to_string(domain)};
  spec.args.insert(spec.args.end(), extra_args.begin(), extra_args.end());
  spec.env = std::move(env);
  spec.log_file = make_temp_dir(service_name) + "/" + service_name + ".log";
  spec.die_with_parent = true;  // a test killed by ctest's timeout leaves no service running
  child_ = std::make_unique<process::ChildProcess>(spec);
}

std::unique_ptr<process::ChildProcess> start_launcher(const std::string& agdds_launch, const std::string& spec_text,
                                                      const std::string& run_dir, int domain,
                                                      const std::vector<std::string>& launcher_args,
                                                      const std::vector<std::string>& job_args) {
  const std::string spec_path = run_dir + "/spec.yaml";
  std::ofstream(spec_path) << spec_text;
  process::ChildSpec spec;
  spec.executable = agdds_launch;
  spec.args = {spec_path, "--bin-dir", std::filesystem::path(agdds_launch).parent_path().string(), "--run-dir", run_dir,
               "--domain", std::to_string(domain)};
  spec.args.insert(spec.args.end(), launcher_args.begin(), launcher_args.end());
  if (!job_args.empty()) {
    spec.args.push_back("--");
    spec.args.insert(spec.args.end(), job_args.begin(), job_args.end());
  }
  spec.log_file = run_dir + "/launch.log";
  spec.die_with_parent = true;
  return std::make_unique<process::ChildProcess>(spec);
}

ServiceProcess::~ServiceProcess() { child_->stop(dds::Millis(10000)); }

std::optional<msg::ServiceStatus> ServiceProcess::wait_ready(dds::Reader<msg::ServiceStatus>& status,
                                                             dds::Millis timeout, std::string* why) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const uint32_t pid = static_cast<uint32_t>(child_->pid());
  while (std::chrono::steady_clock::now() < deadline) {
    if (!child_->running()) {
      if (why) *why = "exited with code " + std::to_string(child_->exit_code()) + "; log:\n" + log_tail();
      return std::nullopt;
    }
    auto s = status.wait_for(
        [&](const msg::ServiceStatus& st) {
          return st.pid() == pid && st.service_name() == service_name_ && st.state() == msg::SERVICE_READY;
        },
        dds::Millis(200));
    if (s) return s;
  }
  if (why) *why = "no READY status within " + std::to_string(timeout.count()) + " ms; log:\n" + log_tail();
  return std::nullopt;
}

int ServiceProcess::stop(dds::Millis grace) { return child_->stop(grace); }

std::string node_modules_dir(std::string* why_not) {
  const std::string dir = std::string(AGDDS_NODE_PACKAGES_DIR) + "/node_modules";
  if (std::system("command -v node > /dev/null 2>&1") != 0) {
    *why_not = "node is not installed: no independent reader available";
    return "";
  }
  if (!std::filesystem::exists(dir + "/@mcap/core/package.json")) {
    *why_not = "the npm packages of " + std::string(AGDDS_NODE_PACKAGES_DIR) +
               " are not installed (tools/install-deps.sh runs npm ci there; it needs the npm registry)";
    return "";
  }
  return dir;
}

}  // namespace agdds::testing
