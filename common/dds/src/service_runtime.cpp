#include "agdds/dds/service_runtime.hpp"

#include <unistd.h>

#include "agdds/dds/shutdown.hpp"

namespace agdds::dds {

ServiceRuntime::ServiceRuntime(const std::string& service_name, const DdsOptions& options, size_t max_pending,
                               Millis heartbeat_period)
    : service_name_(service_name) {
  node_ = std::make_unique<Node>(service_name, options);
  status_ = std::make_unique<StatusPublisher>(*node_, service_name, heartbeat_period);
  executor_ = std::make_unique<SerialExecutor>(max_pending);
  // Inline (no executor): lifecycle commands are answered even while a request runs.
  control_ = std::make_unique<Server<msg::ServiceCommandRequest, msg::ServiceCommandReply>>(
      *node_, topics::service_command_request(), topics::service_command_reply(),
      [this](const msg::ServiceCommandRequest& r) { return on_command(r); });
  spdlog::info("{} up: domain {}, {}", service_name_, node_->domain_id(), node_->profile_source());
}

ServiceRuntime::~ServiceRuntime() {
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
  return 0;
}

}  // namespace agdds::dds
