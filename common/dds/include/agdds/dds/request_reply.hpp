#pragma once
// Request/reply over a pair of topics (Fast DDS 2.9 has no RPC). Requests carry a RequestHeader
// (client_id, request_id) as member `request`, replies a ReplyHeader as member `reply` that echoes
// both; clients keep only replies addressed to them. The correlation lives in the data, so it
// survives recording and replay.

#include <atomic>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <string>

#include "agdds/dds/io.hpp"
#include "agdds/dds/serial_executor.hpp"
#include "agdds/dds/time.hpp"
#include "agdds/expected/expected.hpp"

namespace agdds::dds {

class StatusPublisher;

/// Short text for a reply status ("OK", "INVALID_ARGUMENT", ...).
const char* to_string(msg::ReplyStatus status);

/// Reasons in replies, statuses and frame statuses are string<256> in the IDL: the one limit.
inline constexpr std::size_t kMaxReasonChars = 256;
inline std::string fit_reason(const std::string& reason) { return reason.substr(0, kMaxReasonChars); }

/// Writes `failure` into a reply header (status and the reason, fitted): the one place a reason
/// goes into a reply. Handlers that reply with a payload and a non-OK status use it too.
inline void set_failure(msg::ReplyHeader& header, const Failure& failure) {
  header.status(failure.status);
  header.reason(fit_reason(failure.reason));
}

/// The result of a call: a reply (whose header says whether the request was served), or none
/// with the reason (timeout, no server, write failure).
template <class Rep>
struct CallResult {
  std::optional<Rep> reply;
  std::string error;
  bool stopped = false;  ///< the caller's stop() turned true before a reply came
  explicit operator bool() const { return reply.has_value(); }
  /// True when a reply came and its status is STATUS_OK.
  bool ok() const { return reply && reply->reply().status() == msg::STATUS_OK; }
};

template <class Req, class Rep>
class Client {
 public:
  Client(Node& node, const TopicSpec<Req>& request_topic, const TopicSpec<Rep>& reply_topic)
      : node_(node),
        first_id_(node.next_request_id()),
        writer_(node, request_topic),
        reader_(node, reply_topic, [this](const Rep& r) { on_reply(r); }) {}

  /// Waits until a server's request reader and reply writer are both matched (or `stop`, polled
  /// every few ms, turns true), and until the request writer's last new match is
  /// Node::match_settle() old (node.hpp: the server may not have matched this client back yet).
  /// A client whose server matched long ago goes on at once.
  bool wait_for_server(Millis timeout, const std::function<bool()>& stop = nullptr) {
    return poll_until(
               [&] {
                 if (stop && stop()) return true;
                 if (writer_.matched_readers() == 0 || reader_.matched_writers() == 0) return false;
                 return writer_.since_last_match() >= node_.match_settle();
               },
               timeout) &&
           !(stop && stop());
  }

  /// Fills the request header (client_id, a fresh request_id, stamp), sends, and waits for the
  /// reply with the same ids. `stop`, polled every 100 ms, ends the wait early (Ctrl-C: a caller
  /// does not sit out a 10-minute timeout), and so does the server's going away; a reply arriving
  /// later is logged as late. Safe to call from several threads.
  CallResult<Rep> call(Req request, Millis timeout, const std::function<bool()>& stop = nullptr) {
    const uint64_t id = node_.take_request_id();
    request.request().client_id(node_.client_id());
    request.request().request_id(id);
    request.request().stamp(now_stamp());
    auto promise = std::make_shared<std::promise<Rep>>();
    auto future = promise->get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_[id] = promise;
    }
    CallResult<Rep> result;
    // A server that goes away while the request runs (its reply writer unmatched: stopped, or
    // crashed and its lease ran out) will not reply, even when a restarted one has matched
    // meanwhile. Only servers write replies (a recorder coming and going reads requests).
    const bool had_server = writer_.matched_readers() > 0;
    const int gone_before = reader_.writers_gone();
    if (!writer_.write(request)) {
      result.error = "could not write the request on " + writer_.topic_name();
    } else if (wait_ready(future, timeout, stop, had_server ? gone_before : -1)) {
      result.reply = future.get();
    } else if (stop && stop()) {
      result.stopped = true;
      result.error = "stopped while waiting for the reply on " + reader_.topic_name();
    } else if (had_server && reader_.writers_gone() > gone_before) {
      result.error = "the server went away while the request ran (its writer of " + reader_.topic_name() +
                     " unmatched: it stopped or crashed)";
    } else {
      result.error = "no reply on " + reader_.topic_name() + " within " + std::to_string(timeout.count()) + " ms" +
                     (writer_.matched_readers() == 0 ? " (no server matched)" : "");
    }
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.erase(id);
    return result;
  }

  // Waits in 100 ms slices: ends early when `stop` says so or when a server's writer has gone since
  // the send (`gone_before` >= 0: a crashed server is noticed when its DDS lease ends, 10 s in
  // our profile, instead of after a timeout of minutes).
  bool wait_ready(std::future<Rep>& f, Millis timeout, const std::function<bool()>& stop, int gone_before) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<Millis>(deadline - std::chrono::steady_clock::now());
      if (f.wait_for(std::max(Millis(0), std::min(left, Millis(100)))) == std::future_status::ready) return true;
      if ((stop && stop()) || (gone_before >= 0 && reader_.writers_gone() > gone_before) ||
          std::chrono::steady_clock::now() >= deadline)
        return false;
    }
  }

 private:
  void on_reply(const Rep& r) {
    if (r.reply().client_id() != node_.client_id()) return;  // someone else's reply
    std::shared_ptr<std::promise<Rep>> p;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = pending_.find(r.reply().request_id());
      if (it == pending_.end()) {
        // Below first_id_: a reply the server kept for an earlier client of this node, not late.
        if (r.reply().request_id() >= first_id_)
          spdlog::warn("dds: late or unknown reply {} on {}", r.reply().request_id(), reader_.topic_name());
        return;
      }
      p = it->second;
      pending_.erase(it);
    }
    p->set_value(r);
  }

  Node& node_;
  const uint64_t first_id_;  ///< the node's next request id when this client was made
  Writer<Req> writer_;
  Reader<Rep> reader_;
  std::mutex mutex_;
  std::map<uint64_t, std::shared_ptr<std::promise<Rep>>> pending_;
};

/// Hooks a server reports to (the status publisher implements them).
struct ServerObserver {
  virtual ~ServerObserver() = default;
  virtual void on_request_started() = 0;
  virtual void on_request_finished(msg::ReplyStatus status, const std::string& reason) = 0;
  /// A request refused at once because the executor was full (no started/finished pair).
  virtual void on_request_refused_busy() = 0;
};

template <class Req, class Rep>
class Server {
 public:
  /// Handles one request and returns the reply payload. Use set_failure(reply(), ...) for a
  /// refusal; the server fills client_id, request_id and stamp. Exceptions become STATUS_INTERNAL
  /// (caught here, the one boundary). Services do not build Servers: ServiceRuntime::serve does.
  /// std::nullopt means "not addressed to me": no reply is sent (e.g. a command for another service).
  using Handler = std::function<std::optional<Rep>(const Req&)>;

  /// With an executor, requests run on its worker and are refused with STATUS_BUSY when it is
  /// full; without (nullptr), the handler runs on the DDS thread and must be quick.
  Server(Node& node, const TopicSpec<Req>& request_topic, const TopicSpec<Rep>& reply_topic, Handler handler,
         SerialExecutor* executor = nullptr, ServerObserver* observer = nullptr)
      : handler_(std::move(handler)),
        executor_(executor),
        observer_(observer),
        writer_(node, reply_topic),
        reader_(node, request_topic, [this](const Req& r) { on_request(r); }) {}

  Writer<Rep>& reply_writer() { return writer_; }
  uint64_t served() const { return served_; }

 private:
  void on_request(const Req& req) {
    if (req.request().client_id().size() == 0) {
      spdlog::warn("dds: request on {} without client_id dropped (nobody to reply to)", reader_topic());
      return;
    }
    if (!executor_) {
      if (auto rep = handle(req)) send(req, *rep);
      return;
    }
    // The reply goes out after the executor counts as idle again (see SerialExecutor::try_submit).
    auto reply = std::make_shared<std::optional<Rep>>();
    if (!executor_->try_submit([this, req, reply] { *reply = handle(req); },
                               [this, req, reply] {
                                 if (*reply) send(req, **reply);
                               })) {
      Rep rep;
      set_failure(rep.reply(), {msg::STATUS_BUSY, "service is busy with another request; retry when its status is READY"});
      send(req, rep);
      if (observer_) observer_->on_request_refused_busy();
    }
  }

  // Runs the handler; nullopt when the request is not addressed to this server.
  std::optional<Rep> handle(const Req& req) {
    if (observer_) observer_->on_request_started();
    std::optional<Rep> rep;
    try {
      rep = handler_(req);
    } catch (const std::exception& e) {
      rep = Rep();
      set_failure(rep->reply(), {msg::STATUS_INTERNAL, std::string("internal error: ") + e.what()});
      spdlog::error("request on {} failed: internal error: {}", reader_topic(), e.what());
    }
    if (observer_)
      observer_->on_request_finished(rep ? rep->reply().status() : msg::STATUS_OK,
                                     rep ? rep->reply().reason().to_string() : std::string());
    return rep;
  }

  void send(const Req& req, Rep& rep) {
    rep.reply().client_id(req.request().client_id());
    rep.reply().request_id(req.request().request_id());
    rep.reply().stamp(now_stamp());
    if (rep.reply().status() != msg::STATUS_OK)
      spdlog::warn("request {}#{} on {} refused: {} ({})", req.request().client_id().to_string(),
                   req.request().request_id(), reader_topic(), to_string(rep.reply().status()),
                   rep.reply().reason().to_string());
    writer_.write(rep);
    ++served_;
  }

  const std::string& reader_topic() const { return reader_.topic_name(); }

  Handler handler_;
  SerialExecutor* executor_;
  ServerObserver* observer_;
  Writer<Rep> writer_;
  Reader<Req> reader_;
  std::atomic<uint64_t> served_{0};
};

}  // namespace agdds::dds
