// agdds_launch SPEC: start every service of SPEC as its own process, wait until each is READY,
// run the job (its output passes through), then stop the services and print a summary.
// Ctrl-C stops everything cleanly. Exit code: the job's, or 1 when a service failed.

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/io.hpp"
#include "agdds/dds/shutdown.hpp"
#include "agdds/dds/status_publisher.hpp"
#include "agdds/process/child_process.hpp"
#include "launch_spec.hpp"

namespace fs = std::filesystem;

namespace agdds {
namespace {

using dds::Millis;

struct Running {
  launch::ProcessSpec spec;
  std::unique_ptr<process::ChildProcess> child;
  std::optional<msg::ServiceStatus> last_status;
  int restarts = 0;
  std::optional<std::chrono::steady_clock::time_point> restarted_at;  ///< until its READY is heard
};

std::string timestamp() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

std::string resolve_executable(const std::string& exe, const fs::path& bin_dir) {
  if (exe.find('/') != std::string::npos) return exe;
  const fs::path p = bin_dir / exe;
  if (!fs::exists(p)) throw std::runtime_error("no executable " + p.string() + " (is the project built?)");
  return p.string();
}

int launch_main(int argc, char** argv) {
  dds::install_shutdown_signals();
  agdds::cli::App app{"Start the services of a launch spec as separate processes and run its job"};
  std::string spec_path, bin_dir, run_dir;
  std::vector<std::string> job_args;
  dds::DdsOptions options;
  app.add_option("spec", spec_path, "launch spec (YAML), e.g. deploy/launch/episode.yaml")->required()->check(agdds::cli::ExistingFile);
  app.add_option("--bin-dir", bin_dir, "where the service executables are (default: next to agdds_launch)");
  app.add_option("--run-dir", run_dir, "folder for logs and outputs (default: out/run-<time>)");
  app.add_option("job_args", job_args, "after --: more arguments for the job (they follow the spec's own, so they win)");
  std::string security_dir;
  app.add_option("--security-dir", security_dir,
                 "DDS Security: run each process with DIR/<identity>/profile.xml (deploy/security/make-security.sh "
                 "makes DIR; identity = the spec's, default the service name, the job's orchestrator) and the launcher "
                 "itself with DIR/tools/profile.xml")
      ->check(agdds::cli::ExistingDirectory);
  dds::add_dds_cli_options(app, options);
  AGDDS_CLI_PARSE(app, argc, argv);
  dds::setup_logging("launch", options.log_level);
  if (!security_dir.empty() && !options.profile_file.empty()) {
    std::fprintf(stderr, "agdds_launch: --security-dir gives every process its own profile; it cannot go with --dds-profile\n");
    return 2;
  }
  security_dir = security_dir.empty() ? "" : fs::canonical(security_dir).string();
  auto identity_profile = [&](const std::string& identity) {
    const std::string p = security_dir + "/" + identity + "/profile.xml";
    if (!fs::exists(p))
      throw std::runtime_error("--security-dir " + security_dir + " has no identity '" + identity + "' (" + p +
                               " is missing; deploy/security/make-security.sh makes one per role)");
    return p;
  };

  const launch::LaunchSpec spec = launch::load_launch_spec(spec_path);
  if (bin_dir.empty()) bin_dir = fs::canonical("/proc/self/exe").parent_path().string();
  if (run_dir.empty()) run_dir = "out/run-" + timestamp();
  fs::create_directories(fs::path(run_dir) / "logs");
  run_dir = fs::canonical(run_dir).string();
  const int domain = dds::resolve_domain_id(options);
  const std::vector<std::pair<std::string, std::string>> vars{
      {"RUN_DIR", run_dir}, {"BIN_DIR", bin_dir}, {"SOURCE_DIR", AGDDS_SOURCE_DIR}};

  auto child_args = [&](const launch::ProcessSpec& p) {
    std::vector<std::string> args{"--domain", std::to_string(domain)};
    if (!security_dir.empty()) args.insert(args.end(), {"--dds-profile", identity_profile(p.identity)});
    else if (!options.profile_file.empty()) args.insert(args.end(), {"--dds-profile", options.profile_file});
    for (const auto& a : p.args) args.push_back(launch::expand(a, vars));
    return args;
  };

  std::printf("[launch] %s: %zu service(s) on DDS domain %d, logs in %s/logs\n", spec.name.c_str(),
              spec.services.size(), domain, run_dir.c_str());
  std::fflush(stdout);
  if (!security_dir.empty()) {
    // Every identity the spec needs exists, before anything starts.
    for (const auto& sv : spec.services) identity_profile(sv.identity);
    if (spec.has_job) identity_profile(spec.job.identity);
    options.profile_file = identity_profile("tools");
    std::printf("[launch] DDS Security on: identities from %s\n", security_dir.c_str());
  }
  dds::Node node("agdds_launch", options);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status(), nullptr, 4096);

  std::vector<Running> services;
  int rc = 0;
  // Each start of a service logs to its own file: logs/<name>.log, then <name>.restart1.log, ...
  auto start_service = [&](const launch::ProcessSpec& s, int restarts) {
    const std::string log = run_dir + "/logs/" + s.name + (restarts ? ".restart" + std::to_string(restarts) : "") + ".log";
    process::ChildSpec child{resolve_executable(s.executable, bin_dir), child_args(s), {}, log};
    child.die_with_parent = true;  // a launcher killed with SIGKILL leaves no service running
    return std::make_unique<process::ChildProcess>(child);
  };
  for (const auto& s : spec.services) {
    Running r{s, nullptr, std::nullopt, 0, std::nullopt};
    const auto t0 = std::chrono::steady_clock::now();
    r.child = start_service(s, 0);
    const uint32_t pid = static_cast<uint32_t>(r.child->pid());
    const auto deadline = t0 + std::chrono::milliseconds(static_cast<int>(s.ready_timeout_s * 1000));
    while (!r.last_status && std::chrono::steady_clock::now() < deadline && r.child->running() &&
           !dds::shutdown_requested())
      r.last_status = status.wait_for(
          [&](const msg::ServiceStatus& st) { return st.pid() == pid && st.state() == msg::SERVICE_READY; }, Millis(200));
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.last_status) {
      std::printf("[launch] %-16s FAILED to become READY within %.0f s (%s); log tail:\n%s\n", s.name.c_str(),
                  s.ready_timeout_s, r.child->running() ? "still running" : "exited", r.child->log_tail(2000).c_str());
      rc = 1;
      services.push_back(std::move(r));
      break;
    }
    std::printf("[launch] %-16s READY  pid %-7u %.1f s\n", s.name.c_str(), pid, secs);
    std::fflush(stdout);
    services.push_back(std::move(r));
  }

  // Keeps each service's latest status (the summary's counts) and drains the reader while the job runs.
  auto absorb_status = [&] {
    for (const auto& st : status.take_all())
      for (auto& s : services) {
        if (!s.child || st.pid() != static_cast<uint32_t>(s.child->pid())) continue;
        s.last_status = st;
        if (s.restarted_at && st.state() == msg::SERVICE_READY) {
          std::printf("[launch] %-16s READY again  pid %-7u %.1f s after its restart\n", s.spec.name.c_str(), st.pid(),
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - *s.restarted_at).count());
          std::fflush(stdout);
          s.restarted_at.reset();
        }
      }
  };
  // A service that exited during the job (or, in a spec without a job, while the services run):
  // restarted when its policy allows (true), else false.
  const char* const during = spec.has_job ? "during the job" : "while serving";
  const char* const stopping = spec.has_job ? "stopping the job" : "stopping the services";
  auto restart_if_allowed = [&](Running& s) {
    const int code = s.child->exit_code();
    const bool allowed = s.spec.restart == launch::ProcessSpec::Restart::kOnFailure && code != 0;
    if (!allowed || s.restarts >= s.spec.max_restarts) {
      std::printf("[launch] service %s exited (code %d) %s%s; log tail:\n%s\n", s.spec.name.c_str(), code, during,
                  allowed ? (", " + std::to_string(s.restarts) + " restart(s) used of " + std::to_string(s.spec.max_restarts) +
                             ": " + stopping).c_str()
                          : "",
                  s.child->log_tail(2000).c_str());
      return false;
    }
    const double delay_s = s.spec.restart_delay_s * std::pow(2.0, s.restarts);
    ++s.restarts;
    std::printf("[launch] service %s exited (code %d) %s; restarting it (%d of %d) in %.1f s; log tail:\n%s\n",
                s.spec.name.c_str(), code, during, s.restarts, s.spec.max_restarts, delay_s, s.child->log_tail(1000).c_str());
    std::fflush(stdout);
    if (dds::wait_for_shutdown(Millis(static_cast<long long>(delay_s * 1000)))) return true;  // stopping anyway
    s.child = start_service(s.spec, s.restarts);
    s.restarted_at = std::chrono::steady_clock::now();
    std::printf("[launch] %-16s restarted pid %d, log %s\n", s.spec.name.c_str(), s.child->pid(),
                (s.spec.name + ".restart" + std::to_string(s.restarts) + ".log").c_str());
    std::fflush(stdout);
    return true;
  };

  if (rc == 0 && spec.has_job && !dds::shutdown_requested()) {
    std::printf("[launch] job: %s\n", spec.job.executable.c_str());
    std::fflush(stdout);
    std::vector<std::string> args = child_args(spec.job);
    for (const auto& a : job_args) args.push_back(launch::expand(a, vars));
    process::ChildSpec job_spec{resolve_executable(spec.job.executable, bin_dir), args, {}, ""};
    job_spec.die_with_parent = true;
    process::ChildProcess job(job_spec);
    // The job's output is this terminal's; watch the services while it runs.
    while (job.running() && !dds::shutdown_requested()) {
      for (auto& s : services)
        if (!s.child->running() && !restart_if_allowed(s)) rc = 1;
      if (rc) break;
      absorb_status();
      dds::wait_for_shutdown(Millis(200));
    }
    if (job.running()) {
      if (dds::shutdown_requested())
        std::printf("[launch] %s: stopping the job (SIGTERM, SIGKILL after 10 s), then the services\n",
                    dds::shutdown_signal() == SIGTERM ? "SIGTERM" : "SIGINT");
      std::fflush(stdout);
      job.stop(Millis(10000));
    }
    if (rc == 0) rc = job.exit_code();
    std::printf("[launch] job finished with exit code %d\n", job.exit_code());
  } else if (rc == 0 && !spec.has_job) {
    std::printf("[launch] all services READY; Ctrl-C stops them\n");
    std::fflush(stdout);
    // No job (a host of a LAN deployment): the services are the point; their restart policy holds
    // as during a job, and one that dies past it stops the others.
    while (!dds::wait_for_shutdown(Millis(200))) {
      for (auto& s : services)
        if (!s.child->running() && !restart_if_allowed(s)) rc = 1;
      if (rc) break;
      absorb_status();
    }
  }

  absorb_status();
  std::printf(
      "[launch] stopping services\n| service | pid | exit | restarts | served | rejected | last error |\n"
      "|---|---:|---:|---:|---:|---:|---|\n");
  for (auto it = services.rbegin(); it != services.rend(); ++it) {
    const int code = it->child->stop(Millis(10000));
    if (code != 0) rc = rc ? rc : 1;
    std::printf("| %s | %d | %d | %d | %lu | %lu | %s |\n", it->spec.name.c_str(), it->child->pid(), code, it->restarts,
                it->last_status ? (unsigned long)it->last_status->requests_served() : 0UL,
                it->last_status ? (unsigned long)it->last_status->requests_rejected() : 0UL,
                it->last_status ? it->last_status->last_error().c_str() : "");
  }
  // Stopped by Ctrl-C / SIGTERM: 128 + the signal, as a shell reports it (the job's report says where it stopped).
  if (dds::shutdown_requested() && dds::shutdown_signal() > 0) rc = 128 + dds::shutdown_signal();
  std::printf("[launch] done: exit code %d, run folder %s\n", rc, run_dir.c_str());
  return rc;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::launch_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_launch: %s\n", e.what());
    return 1;
  }
}
