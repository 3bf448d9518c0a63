#pragma once
// The service kit: what every service process has, and the one way a service declares its DDS side.
// A service says what it serves and with which handlers; the kit does the rest: the Node, the
// status heartbeat (STARTING -> READY <-> BUSY -> STOPPING, set by the kit alone; STOPPING is
// final), one request thread shared by every served topic (a request arriving while another runs
// gets STATUS_BUSY at once), reply headers, Failure -> reply status and reason, exceptions -> one
// STATUS_INTERNAL reply, the lifecycle commands (PING, DESCRIBE, SHUTDOWN), and an orderly stop.
//
//   int main(int argc, char** argv) {
//     agdds::dds::install_shutdown_signals();
//     ... parse flags ...
//     agdds::dds::ServiceRuntime runtime("arm_sim", dds_options);
//     ArmSimAdapter adapter(runtime, config);   // calls runtime.serve(...) in its constructor
//     return runtime.run();                     // READY until SIGINT/SIGTERM/SHUTDOWN
//   }
//
// Threads, per callback:
//  - serve() handlers: the service's request thread, one at a time (across all served topics).
//  - subscribe() callbacks: a DDS listener thread; several topics' callbacks may run concurrently
//    with each other, with handlers and with worker jobs.
//  - start_worker() jobs: that worker's own thread, one job at a time.
//  - describe_with() fields: a DDS listener thread, while a handler or job may be running.
// Call serve/subscribe/start_worker last in the adapter's constructor: callbacks may run as soon as
// they are registered. run() stops all of them (subscriptions first, then workers, then the
// request thread) before it returns, so an adapter declared after the runtime is destroyed
// while nothing calls it any more.

#include <functional>
#include <memory>
#include <atomic>
#include <mutex>
#include <set>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agdds/dds/latest_input_worker.hpp"
#include "agdds/dds/node.hpp"
#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/serial_executor.hpp"
#include "agdds/dds/status_publisher.hpp"
#include "agdds/expected/expected.hpp"

namespace agdds::dds {

class ServiceRuntime {
 public:
  /// `max_pending`: requests that may queue behind a running one before BUSY replies. Throws
  /// std::runtime_error, naming the other instance, when another instance of `service_name` is
  /// already on the domain (heard within `duplicate_check` of joining; an instance on this host
  /// whose pid is gone does not count, so a restart after a crash is not refused).
  ServiceRuntime(const std::string& service_name, const DdsOptions& options, size_t max_pending = 0,
                 Millis heartbeat_period = Millis(1000), Millis duplicate_check = Millis(700));
  ~ServiceRuntime();
  ServiceRuntime(const ServiceRuntime&) = delete;
  ServiceRuntime& operator=(const ServiceRuntime&) = delete;

  Node& node() { return *node_; }
  const std::string& service_name() const { return service_name_; }
  /// The state the heartbeat reports now.
  msg::ServiceState state() const { return status_->state(); }

  /// Serves requests of `request_topic` with `handler` and replies on `reply_topic`. The handler
  /// returns the reply payload (status OK, or a non-OK status it set itself together with a
  /// payload, see set_failure), or a Failure (an empty reply with its status and reason). It runs
  /// on the request thread; the status is BUSY meanwhile.
  template <class Req, class Rep>
  void serve(const TopicSpec<Req>& request_topic, const TopicSpec<Rep>& reply_topic,
             std::function<Expected<Rep>(const Req&)> handler) {
    auto server = std::make_shared<Server<Req, Rep>>(
        *node_, request_topic, reply_topic,
        [h = std::move(handler)](const Req& req) -> std::optional<Rep> {
          Expected<Rep> result = h(req);
          if (result) return std::move(result).value();
          Rep rep;
          set_failure(rep.reply(), result.failure());
          return rep;
        },
        executor_.get(), status_.get());
    std::lock_guard<std::mutex> lock(mutex_);
    servers_.push_back(std::move(server));
  }

  /// Calls `on_sample` for every sample of `topic`, on a DDS listener thread: keep it short (check,
  /// convert, submit to a worker). `max_queue` as for Reader.
  template <class T>
  void subscribe(const TopicSpec<T>& topic, std::function<void(const T&)> on_sample, size_t max_queue = 256) {
    auto reader = std::make_shared<Reader<T>>(*node_, topic, std::move(on_sample), max_queue);
    std::lock_guard<std::mutex> lock(mutex_);
    subscriptions_.push_back(std::move(reader));
  }

  /// A LatestInputWorker whose jobs count as work in the status (BUSY while one runs) and whose
  /// exceptions are logged and shown as last_error. The runtime owns it and stops it in run().
  template <class Input>
  LatestInputWorker<Input>& start_worker(typename LatestInputWorker<Input>::Job job,
                                         typename LatestInputWorker<Input>::Supersedes supersedes = nullptr) {
    typename LatestInputWorker<Input>::Hooks hooks{[this] { status_->on_work_started(); },
                                                   [this] { status_->on_work_finished(); },
                                                   [this](const std::string& what) { on_worker_failed(what); }};
    auto worker = std::make_shared<LatestInputWorker<Input>>(std::move(job), std::move(supersedes), std::move(hooks));
    LatestInputWorker<Input>& ref = *worker;
    std::lock_guard<std::mutex> lock(mutex_);
    workers_.push_back({worker, [w = worker.get()] { w->stop(); }});
    return ref;
  }

  /// Adds the service's own fields to what DESCRIBE answers (a JSON object merged into the base
  /// fields service, pid, domain_id and dds_profile). Runs on a DDS listener thread.
  void describe_with(std::function<nlohmann::json()> fields) { describe_fields_ = std::move(fields); }
  /// DESCRIBE's JSON as text: the base fields plus the service's.
  std::string describe() const;

  /// Shows `reason` as the status' last_error (the state does not change). Any thread.
  void record_error(const std::string& reason) { status_->record_error(reason); }

  /// Publishes READY, waits for SIGINT/SIGTERM or a SHUTDOWN command, publishes STOPPING, stops
  /// every subscription and worker and lets the running request finish. Returns the exit code: 0,
  /// or 1 when it stopped as the newer of two instances of the service on the domain.
  int run();

 private:
  std::optional<msg::ServiceCommandReply> on_command(const msg::ServiceCommandRequest& req);
  void on_worker_failed(const std::string& what);
  /// A status of another instance of this service that is alive (not STOPPING, its pid alive
  /// when it is on this host): its instance id, else "".
  std::string other_live_instance(const msg::ServiceStatus& s) const;
  /// Later arrivals (slow discovery, or two started at once): the newer instance stops (run()
  /// returns 1), the older logs the conflict once and shows it as last_error.
  void on_status_heard(const msg::ServiceStatus& s);
  std::string duplicate_message(const msg::ServiceStatus& other) const;
  /// Subscriptions, then workers, then the request thread, then the servers. Idempotent.
  void stop_serving();

  struct WorkerEntry {
    std::shared_ptr<void> worker;
    std::function<void()> stop;
  };

  std::string service_name_;
  std::function<nlohmann::json()> describe_fields_;
  std::unique_ptr<Node> node_;
  std::unique_ptr<StatusPublisher> status_;
  std::unique_ptr<SerialExecutor> executor_;
  std::unique_ptr<Server<msg::ServiceCommandRequest, msg::ServiceCommandReply>> control_;
  std::unique_ptr<Reader<msg::ServiceStatus>> others_;  ///< the status topic, for other instances of this service
  std::mutex mutex_;
  std::set<std::string> conflicts_reported_;  ///< guarded by mutex_
  std::atomic<bool> duplicate_{false};        ///< this is the newer of two instances: stopping
  std::vector<std::shared_ptr<void>> servers_;
  std::vector<std::shared_ptr<void>> subscriptions_;
  std::vector<WorkerEntry> workers_;
};

}  // namespace agdds::dds
