// agdds_status: lists the services publishing on a domain (state, pid, uptime, requests, last
// error) and sends lifecycle commands to them.
//
//   agdds_status [--domain N] [--listen-s 2.5]         table of the services heard
//   agdds_status --command describe --service arm_sim  (ping | describe | shutdown; --service '*' = every service)
//
// A command first learns which services exist from their status heartbeats (TRANSIENT_LOCAL: a
// new reader gets each live service's latest status as soon as it matches), waits until every one
// of them has matched the command topics, sends once, and collects a reply from each addressed
// instance: one line per service. Exit codes: 0 every addressed service answered OK; 1 one did not
// answer or refused (named); 2 no service of that name is on the domain.

#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/io.hpp"
#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/shutdown.hpp"
#include "agdds/dds/status_publisher.hpp"

namespace agdds {
namespace {

using Clock = std::chrono::steady_clock;

int send_command(dds::Node& node, const std::string& command,
                 const std::string& service, double listen_s, double timeout_s) {
  // Command topics first, so their discovery overlaps the listening.
  dds::Writer<msg::ServiceCommandRequest> requests(node, dds::topics::service_command_request());
  dds::Reader<msg::ServiceCommandReply> replies(node, dds::topics::service_command_reply(), nullptr, 1024);
  // A named call ends once its service is heard (after at least 0.5 s). '*' listens at least
  // `listen_s`, then on while instances keep appearing (until none new for `listen_s`). Either
  // waits for matched status writers not heard yet, at most 4 x listen_s: on a loaded machine
  // services are discovered over seconds, not at once.
  const dds::Millis listen(static_cast<int>(listen_s * 1000));
  dds::HeardRules rules;
  rules.min_listen = service == "*" ? listen : dds::Millis(500);
  rules.max_listen = 4 * listen;
  rules.quiet = service == "*" ? listen : dds::Millis(0);
  rules.wanted = [&](const msg::ServiceStatus& s) { return service == "*" || s.service_name().to_string() == service; };
  std::map<std::string, msg::ServiceStatus> live;  // instance id -> latest status, not STOPPING
  for (const auto& st : dds::heard_services(node, rules))
    if (st.state() != msg::SERVICE_STOPPING) live.emplace(st.instance_id().to_string(), st);
  std::map<std::string, std::string> addressed;  // instance id -> service name
  std::set<std::string> names;
  for (const auto& [id, s] : live) {
    names.insert(s.service_name().to_string());
    if (service == "*" || s.service_name().to_string() == service) addressed.emplace(id, s.service_name().to_string());
  }
  if (addressed.empty()) {
    std::string heard;
    for (const auto& n : names) heard += (heard.empty() ? "" : ", ") + n;
    if (service == "*")
      std::fprintf(stderr, "agdds_status: no service heard on domain %d within %.1f s\n", node.domain_id(), 4 * listen_s);
    else
      std::fprintf(stderr, "agdds_status: no service '%s' on domain %d (heard: %s)\n", service.c_str(), node.domain_id(),
                   heard.empty() ? "none" : heard.c_str());
    return 2;
  }
  // Every live service reads commands and writes replies: wait until each has matched both
  // topics, so the one request reaches all of them and no reply goes to a reader not yet there.
  const int n = static_cast<int>(live.size());
  dds::poll_until([&] { return dds::shutdown_requested() || (requests.matched_readers() >= n && replies.matched_writers() >= n); },
                  dds::Millis(5000));
  std::this_thread::sleep_for(node.match_settle());  // the other sides match these writers back (node.hpp)

  msg::ServiceCommandRequest req;
  req.service_name(service);
  req.command(command == "ping" ? msg::COMMAND_PING : command == "describe" ? msg::COMMAND_DESCRIBE : msg::COMMAND_SHUTDOWN);
  req.request().client_id(node.client_id());
  req.request().request_id(1);
  req.request().stamp(dds::now_stamp());
  if (!requests.write(req)) {
    std::fprintf(stderr, "agdds_status: could not write the command\n");
    return 1;
  }
  std::map<std::string, msg::ServiceCommandReply> got;  // instance id -> reply
  const auto deadline = Clock::now() + dds::Millis(static_cast<int>(timeout_s * 1000));
  while (got.size() < addressed.size() && Clock::now() < deadline && !dds::shutdown_requested()) {
    auto r = replies.take(dds::Millis(50));
    if (!r || r->reply().client_id() != node.client_id() || r->reply().request_id() != 1) continue;
    got[r->instance_id().to_string()] = *r;
  }
  int rc = 0;
  for (const auto& [id, name] : addressed) {
    const auto it = got.find(id);
    if (it == got.end()) {
      std::printf("%s (%s): no reply within %.1f s\n", name.c_str(), id.c_str(), timeout_s);
      rc = 1;
      continue;
    }
    const msg::ServiceCommandReply& r = it->second;
    std::printf("%s (%s): %s %s%s%s\n", name.c_str(), id.c_str(), dds::to_string(r.state()),
                dds::to_string(r.reply().status()), r.reply().reason().size() ? (": " + r.reply().reason().to_string()).c_str() : "",
                r.info().size() ? (std::string("\n") + r.info().to_string()).c_str() : "");
    if (r.reply().status() != msg::STATUS_OK) rc = 1;
  }
  // Replies of instances no heartbeat announced (started during the listening): shown, not required.
  for (const auto& [id, r] : got)
    if (!addressed.count(id))
      std::printf("%s (%s): %s %s (started while listening)\n", r.service_name().c_str(), id.c_str(),
                  dds::to_string(r.state()), dds::to_string(r.reply().status()));
  if (rc) {
    std::string missing;
    for (const auto& [id, name] : addressed)
      if (!got.count(id) || got[id].reply().status() != msg::STATUS_OK) missing += (missing.empty() ? "" : ", ") + name;
    std::fprintf(stderr, "agdds_status: %s did not answer %s with OK\n", missing.c_str(), command.c_str());
  }
  return rc;
}

int status_main(int argc, char** argv) {
  dds::install_shutdown_signals();
  agdds::cli::App app{"Services on a DDS domain: status table and lifecycle commands"};
  dds::DdsOptions options;
  dds::add_dds_cli_options(app, options);
  double listen_s = 2.5, command_listen_s = 2.0, timeout_s = 5.0;
  std::string command, service = "*";
  app.add_option("--listen-s", listen_s, "table: how long to listen for heartbeats");
  agdds::cli::Option* command_option =
      app.add_option("--command", command, "send a lifecycle command to every addressed service and print each reply")
          ->check(agdds::cli::IsMember({"ping", "describe", "shutdown"}));
  // Without --command, --service would be ignored and the table of every service printed.
  app.add_option("--service", service, "with --command: the service it is for ('*' = every service heard)")->needs(command_option);
  app.add_option("--discover-s", command_listen_s, "with --command: how long to listen for the services' heartbeats first")
      ->needs(command_option);
  app.add_option("--timeout-s", timeout_s, "with --command: how long to wait for the replies")->needs(command_option);
  AGDDS_CLI_PARSE(app, argc, argv);
  dds::setup_logging("status", options.log_level);
  dds::Node node("agdds_status", options);
  if (!command.empty()) return send_command(node, command, service, command_listen_s, timeout_s);

  const auto heard = dds::heard_services(node, dds::Millis(static_cast<int>(listen_s * 1000)));
  std::printf("| service | instance | state | uptime (s) | served | rejected | last error |\n|---|---|---|---:|---:|---:|---|\n");
  for (const auto& s : heard)
    std::printf("| %s | %s | %s | %.1f | %lu | %lu | %s |\n", s.service_name().c_str(), s.instance_id().c_str(),
                dds::to_string(s.state()), s.uptime_s(), (unsigned long)s.requests_served(),
                (unsigned long)s.requests_rejected(), s.last_error().c_str());
  if (heard.empty()) std::printf("(no service heard on domain %d within %.1f s)\n", node.domain_id(), listen_s);
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::status_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_status: %s\n", e.what());
    return 1;
  }
}
