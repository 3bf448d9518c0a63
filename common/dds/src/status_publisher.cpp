#include "agdds/dds/status_publisher.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>

#include "agdds/dds/shutdown.hpp"

namespace agdds::dds {

const char* to_string(msg::ServiceState state) {
  switch (state) {
    case msg::SERVICE_STARTING: return "STARTING";
    case msg::SERVICE_READY: return "READY";
    case msg::SERVICE_BUSY: return "BUSY";
    case msg::SERVICE_ERROR: return "ERROR";
    case msg::SERVICE_STOPPING: return "STOPPING";
  }
  return "UNKNOWN";
}

const char* to_string(msg::ReplyStatus status) {
  switch (status) {
    case msg::STATUS_OK: return "OK";
    case msg::STATUS_INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case msg::STATUS_NOT_FOUND: return "NOT_FOUND";
    case msg::STATUS_FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case msg::STATUS_BUSY: return "BUSY";
    case msg::STATUS_UNREACHABLE: return "UNREACHABLE";
    case msg::STATUS_INTERNAL: return "INTERNAL";
  }
  return "UNKNOWN";
}

std::vector<msg::ServiceStatus> heard_services(Node& node, const HeardRules& rules) {
  Reader<msg::ServiceStatus> reader(node, topics::service_status(), nullptr, 4096);
  std::map<std::string, msg::ServiceStatus> latest;  // by instance id
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_new = start;
  auto wanted_heard = [&] {
    if (!rules.wanted) return true;
    for (const auto& [id, s] : latest)
      if (s.state() != msg::SERVICE_STOPPING && rules.wanted(s)) return true;
    return false;
  };
  while (!shutdown_requested()) {
    const auto now = Clock::now();
    if (now - start >= rules.max_listen) break;
    if (now - start >= rules.min_listen && now - last_new >= rules.quiet &&
        static_cast<int>(latest.size()) >= reader.matched_writers() && wanted_heard())
      break;
    if (auto s = reader.take(Millis(50))) {
      if (!latest.count(s->instance_id().to_string())) last_new = Clock::now();
      latest[s->instance_id().to_string()] = *s;
    }
  }
  for (auto& s : reader.take_all()) latest[s.instance_id().to_string()] = s;
  std::vector<msg::ServiceStatus> out;
  for (auto& [id, s] : latest) out.push_back(std::move(s));
  std::stable_sort(out.begin(), out.end(), [](const msg::ServiceStatus& a, const msg::ServiceStatus& b) {
    return a.service_name() < b.service_name();
  });
  return out;
}

namespace {
std::string make_instance_id() {
  char host[128] = {0};
  gethostname(host, sizeof(host) - 1);
  std::string id = std::string(host) + ":" + std::to_string(getpid());
  return id.size() > 64 ? id.substr(id.size() - 64) : id;
}
}  // namespace

StatusPublisher::StatusPublisher(Node& node, const std::string& service_name, Millis period)
    : writer_(node, topics::service_status()),
      service_name_(service_name),
      instance_id_(make_instance_id()),
      period_(period),
      start_ns_(monotonic_ns()) {
  publish_now();
  thread_ = std::thread([this] { loop(); });
}

StatusPublisher::~StatusPublisher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    state_ = msg::SERVICE_STOPPING;
  }
  cv_.notify_all();
  thread_.join();
  publish_now();
  // Give reliable readers a moment to receive the final word before the participant goes.
  writer_.wait_for_acknowledgments(Millis(300));
}

void StatusPublisher::set_state(msg::ServiceState state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ == state || state_ == msg::SERVICE_STOPPING) return;
    state_ = state;
  }
  publish_now();
}

msg::ServiceState StatusPublisher::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

void StatusPublisher::record_error(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_error_ = reason;
}

msg::ServiceStatus StatusPublisher::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  msg::ServiceStatus s;
  s.header().stamp(now_stamp());
  s.header().seq(heartbeat_seq_);
  s.service_name(service_name_);
  s.instance_id(instance_id_);
  s.state(state_);
  s.last_error(fit_reason(last_error_));
  s.heartbeat_seq(heartbeat_seq_);
  s.pid(static_cast<uint32_t>(getpid()));
  s.uptime_s(uptime_s());
  s.requests_served(served_);
  s.requests_rejected(rejected_);
  return s;
}

void StatusPublisher::publish_now() {
  msg::ServiceStatus s = snapshot();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++heartbeat_seq_;
  }
  writer_.write(s);
}

void StatusPublisher::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    if (cv_.wait_for(lock, period_, [&] { return stopping_; })) break;
    lock.unlock();
    publish_now();
    lock.lock();
  }
}

void StatusPublisher::on_work_started() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++running_work_;
  }
  set_state(msg::SERVICE_BUSY);
}

void StatusPublisher::on_work_finished() {
  bool idle;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --running_work_;
    idle = running_work_ <= 0;
  }
  if (idle && state() == msg::SERVICE_BUSY) set_state(msg::SERVICE_READY);
}

void StatusPublisher::on_request_started() { on_work_started(); }

void StatusPublisher::on_request_finished(msg::ReplyStatus status, const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status == msg::STATUS_OK) {
      ++served_;
    } else {
      ++rejected_;
      last_error_ = std::string(to_string(status)) + ": " + reason;
    }
  }
  on_work_finished();
}

void StatusPublisher::on_request_refused_busy() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++rejected_;
  last_error_ = "BUSY: a request arrived while another was running";
}

double StatusPublisher::uptime_s() const { return 1e-9 * static_cast<double>(monotonic_ns() - start_ns_); }

}  // namespace agdds::dds
