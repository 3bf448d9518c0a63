#pragma once
// The heartbeat of a service: a ServiceStatus sample every period and on every state change, with
// request counters and the last error. Every service has exactly one (ServiceRuntime owns it and
// is the only one that sets its state). STOPPING is final: once set, no other state replaces it
// (a job finishing during shutdown does not turn the service READY again).

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "agdds/dds/io.hpp"
#include <functional>

#include "agdds/dds/request_reply.hpp"

namespace agdds::dds {

const char* to_string(msg::ServiceState state);

/// When a listen for service heartbeats (heard_services) ends: at `max_listen`, or earlier once
/// all of these hold: `min_listen` has passed, every matched status writer has been heard, no new
/// instance appeared for `quiet`, and (when `wanted` is given) a heard instance that is not
/// STOPPING satisfies `wanted`.
struct HeardRules {
  Millis min_listen{0};
  Millis max_listen{0};
  Millis quiet{0};
  std::function<bool(const msg::ServiceStatus&)> wanted;
};

/// The services heard on `node`'s domain: the latest ServiceStatus of each instance (by
/// instance_id), sorted by service name, then instance id. Services publish a heartbeat every
/// second, and the status QoS (transient local) hands a new reader each live writer's last
/// heartbeats as soon as it matches. The latest state may be STOPPING (a service on its way out).
/// Returns early on shutdown.
std::vector<msg::ServiceStatus> heard_services(Node& node, const HeardRules& rules);
/// Listens the whole of `listen`; when more status writers are matched than instances heard by
/// then, up to `grace` longer for their heartbeats.
inline std::vector<msg::ServiceStatus> heard_services(Node& node, Millis listen, Millis grace = Millis(2000)) {
  return heard_services(node, HeardRules{listen, listen + grace, Millis(0), nullptr});
}

class StatusPublisher : public ServerObserver {
 public:
  StatusPublisher(Node& node, const std::string& service_name, Millis period = Millis(1000));
  ~StatusPublisher() override;  ///< publishes a final STOPPING status

  /// Changes the state (ignored once STOPPING) and publishes at once.
  void set_state(msg::ServiceState state);
  msg::ServiceState state() const;
  /// Records an error reason (shown as last_error) without changing the state.
  void record_error(const std::string& reason);
  const std::string& instance_id() const { return instance_id_; }
  /// Seconds since this publisher (the service) started, as its heartbeats report it.
  double uptime_s() const;
  const std::string& service_name() const { return service_name_; }
  /// The sample that would be published now.
  msg::ServiceStatus snapshot() const;

  /// Work other than requests (worker jobs): BUSY while any work runs, READY after.
  void on_work_started();
  void on_work_finished();

  // ServerObserver: BUSY while a request runs, READY after; counts served and rejected.
  void on_request_started() override;
  void on_request_finished(msg::ReplyStatus status, const std::string& reason) override;
  void on_request_refused_busy() override;

 private:
  void publish_now();
  void loop();

  Writer<msg::ServiceStatus> writer_;
  const std::string service_name_;
  const std::string instance_id_;
  const Millis period_;
  const int64_t start_ns_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  msg::ServiceState state_ = msg::SERVICE_STARTING;
  std::string last_error_;
  uint64_t heartbeat_seq_ = 0;
  uint64_t served_ = 0;
  uint64_t rejected_ = 0;
  int running_work_ = 0;  ///< requests and worker jobs running now
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace agdds::dds
