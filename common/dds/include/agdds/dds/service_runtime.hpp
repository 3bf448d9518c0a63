#pragma once
// What every service process has: its Node, its status heartbeat, one SerialExecutor for its
// requests, and the lifecycle commands (PING, DESCRIBE, SHUTDOWN) on the service command topics.
//
//   int main(int argc, char** argv) {
//     agdds::dds::install_shutdown_signals();
//     ... parse flags ...
//     agdds::dds::ServiceRuntime runtime("arm_sim", dds_options);
//     ArmSimAdapter adapter(runtime, config);   // creates its Servers on runtime.executor()
//     return runtime.run();                     // READY until SIGINT/SIGTERM/SHUTDOWN
//   }

#include <functional>
#include <memory>
#include <string>

#include "agdds/dds/node.hpp"
#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/serial_executor.hpp"
#include "agdds/dds/status_publisher.hpp"

namespace agdds::dds {

class ServiceRuntime {
 public:
  /// `max_pending`: requests that may queue behind a running one before BUSY replies.
  ServiceRuntime(const std::string& service_name, const DdsOptions& options, size_t max_pending = 0,
                 Millis heartbeat_period = Millis(1000));
  ~ServiceRuntime();

  Node& node() { return *node_; }
  StatusPublisher& status() { return *status_; }
  SerialExecutor& executor() { return *executor_; }
  const std::string& service_name() const { return service_name_; }

  /// What DESCRIBE answers (a JSON object as text); by default name, pid, domain and profile.
  void set_describe(std::function<std::string()> describe) { describe_ = std::move(describe); }

  /// Publishes READY, waits for SIGINT/SIGTERM or a SHUTDOWN command, publishes STOPPING and lets
  /// the running request finish. Returns the process exit code (0).
  int run();

 private:
  std::optional<msg::ServiceCommandReply> on_command(const msg::ServiceCommandRequest& req);

  std::string service_name_;
  std::function<std::string()> describe_;
  std::unique_ptr<Node> node_;
  std::unique_ptr<StatusPublisher> status_;
  std::unique_ptr<SerialExecutor> executor_;
  std::unique_ptr<Server<msg::ServiceCommandRequest, msg::ServiceCommandReply>> control_;
};

}  // namespace agdds::dds
