#include "agdds/dds/service_runtime.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>

#include "agdds/dds/shutdown.hpp"
#include "agdds/dds/time.hpp"

namespace agdds::dds {

ServiceRuntime::ServiceRuntime(const std::string& service_name, const DdsOptions& options, size_t max_pending,
                               Millis heartbeat_period, Millis duplicate_check)
    : service_name_(service_name) {
  node_ = std::make_unique<Node>(service_name, options);
  // Another instance of this service already here? The status topic is TRANSIENT_LOCAL: each live
  // instance's latest status arrives once its writer has matched (~0.1-0.3 s on one host).
  if (duplicate_check.count() > 0)
    for (const auto& s : heard_services(*node_, duplicate_check))
      if (!other_live_instance(s).empty()) throw std::runtime_error(duplicate_message(s));
  status_ = std::make_unique<StatusPublisher>(*node_, service_name, heartbeat_period);
  executor_ = std::make_unique<SerialExecutor>(max_pending);
  // Inline (no executor): lifecycle commands are answered even while a request runs.
  control_ = std::make_unique<Server<msg::ServiceCommandRequest, msg::ServiceCommandReply>>(
      *node_, topics::service_command_request(), topics::service_command_reply(),
      [this](const msg::ServiceCommandRequest& r) { return on_command(r); });
  others_ = std::make_unique<Reader<msg::ServiceStatus>>(*node_, topics::service_status(),
                                                         [this](const msg::ServiceStatus& s) { on_status_heard(s); });
  spdlog::info("{} up: domain {}, {}", service_name_, node_->domain_id(), node_->profile_source());
}

std::string ServiceRuntime::other_live_instance(const msg::ServiceStatus& s) const {
  const std::string id = s.instance_id().to_string();
  if (s.service_name().to_string() != service_name_ || s.state() == msg::SERVICE_STOPPING) return "";
  if (status_ && id == status_->instance_id()) return "";
  // "host:pid": on this host, a pid that is gone is a crashed instance whose last samples linger
  // until its DDS lease ends.
  char host[128] = {0};
  gethostname(host, sizeof(host) - 1);
  const std::size_t colon = id.rfind(':');
  if (colon != std::string::npos && id.substr(0, colon) == host) {
    const long pid = std::strtol(id.c_str() + colon + 1, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return "";
    if (pid == getpid()) return "";
  }
  return id;
}

std::string ServiceRuntime::duplicate_message(const msg::ServiceStatus& other) const {
  const std::string d = std::to_string(node_->domain_id());
  return "another " + service_name_ + " is already running on domain " + d + " (instance " +
         other.instance_id().to_string() + ", " + to_string(other.state()) + "): stop it (agdds_status --domain " + d +
         " --command shutdown --service " + service_name_ + ") or use another --domain";
}

void ServiceRuntime::on_status_heard(const msg::ServiceStatus& s) {
  const std::string other = other_live_instance(s);
  if (other.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!conflicts_reported_.insert(other).second) return;
  }
  // Heard after joining (discovery took longer than the check, or both started at once): the
  // newer instance (later start; on a tie, the greater instance id) stops with the reason, the
  // older one keeps serving and shows the conflict as last_error. A start time is the sample's
  // stamp minus the uptime it reports: the uptime alone is as old as the sample (TRANSIENT_LOCAL
  // hands over the last one, up to a heartbeat period old).
  const double my_start = to_seconds(now_stamp()) - status_->uptime_s();
  const double their_start = to_seconds(s.header().stamp()) - s.uptime_s();
  const bool newer = my_start > their_start + 0.05 ||
                     (std::abs(my_start - their_start) <= 0.05 && status_->instance_id() > other);
  if (newer) {
    spdlog::critical("{}: {}", service_name_, duplicate_message(s));
    duplicate_ = true;
    request_shutdown();
    return;
  }
  spdlog::error("{}: another instance {} is on domain {}: requests and replies of the two will mix; stop one", service_name_,
                other, node_->domain_id());
  status_->record_error("another " + service_name_ + " instance " + other + " is on this domain");
}

ServiceRuntime::~ServiceRuntime() {
  others_.reset();
  stop_serving();
  control_.reset();
  executor_.reset();
  status_.reset();
  node_.reset();
}

void ServiceRuntime::stop_serving() {
  std::vector<std::shared_ptr<void>> subscriptions, servers;
  std::vector<WorkerEntry> workers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    subscriptions.swap(subscriptions_);
    workers.swap(workers_);
    servers.swap(servers_);
  }
  subscriptions.clear();  // no new input from here on
  for (auto& w : workers) w.stop();
  workers.clear();
  executor_->stop();  // lets the running request finish; pending ones are dropped
  servers.clear();
}

std::string ServiceRuntime::describe() const {
  nlohmann::json j{{"service", service_name_},
                   {"pid", getpid()},
                   {"domain_id", node_->domain_id()},
                   {"dds_profile", node_->profile_source()}};
  if (describe_fields_) j.update(describe_fields_());  // the service's own fields; base keys it repeats are its to set
  return j.dump();
}

void ServiceRuntime::on_worker_failed(const std::string& what) {
  spdlog::error("{}: worker job failed: {}", service_name_, what);
  status_->record_error("internal error: " + what);
}

std::optional<msg::ServiceCommandReply> ServiceRuntime::on_command(const msg::ServiceCommandRequest& req) {
  const std::string target = req.service_name().to_string();
  if (target != "*" && target != service_name_) return std::nullopt;
  msg::ServiceCommandReply rep;
  rep.service_name(service_name_);
  rep.instance_id(status_->instance_id());
  rep.state(status_->state());
  switch (req.command()) {
    case msg::COMMAND_PING:
      break;
    case msg::COMMAND_DESCRIBE: {
      std::string info = describe();
      if (info.size() > 2047) info = info.substr(0, 2047);
      rep.info(info);
      break;
    }
    case msg::COMMAND_SHUTDOWN:
      spdlog::info("{}: shutdown requested by {}", service_name_, req.request().client_id().to_string());
      rep.state(msg::SERVICE_STOPPING);
      request_shutdown();
      break;
    default:
      set_failure(rep.reply(), Failure::invalid_argument("unknown command " + std::to_string(static_cast<int>(req.command()))));
  }
  return rep;
}

int ServiceRuntime::run() {
  status_->set_state(msg::SERVICE_READY);
  wait_for_shutdown();
  spdlog::info("{}: stopping{}", service_name_,
               shutdown_signal() ? " on signal " + std::to_string(shutdown_signal()) : std::string());
  status_->set_state(msg::SERVICE_STOPPING);  // final: nothing sets another state after it
  control_->reply_writer().wait_for_acknowledgments(Millis(500));
  stop_serving();
  return duplicate_ ? 1 : 0;  // a newer duplicate instance stopped: not a clean exit
}

}  // namespace agdds::dds
