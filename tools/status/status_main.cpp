// agdds_status: lists the services publishing on a domain (state, pid, uptime, requests, last
// error) and sends lifecycle commands to them.
//
//   agdds_status [--domain N] [--listen-s 2]          table of the services heard
//   agdds_status --command describe --service arm_sim  (ping | describe | shutdown; service "*" = all)

#include <cstdio>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/io.hpp"
#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/shutdown.hpp"
#include "agdds/dds/status_publisher.hpp"

namespace agdds {
namespace {

int status_main(int argc, char** argv) {
  dds::install_shutdown_signals();
  CLI::App app{"Services on a DDS domain: status table and lifecycle commands"};
  dds::DdsOptions options;
  dds::add_dds_cli_options(app, options);
  double listen_s = 2.5;
  std::string command, service = "*";
  app.add_option("--listen-s", listen_s, "how long to listen for heartbeats");
  CLI::Option* command_option =
      app.add_option("--command", command, "send a lifecycle command")->check(CLI::IsMember({"ping", "describe", "shutdown"}));
  // Without --command, --service would be ignored and the table of every service printed.
  app.add_option("--service", service, "with --command: service the command is for (* = every service)")
      ->needs(command_option);
  CLI11_PARSE(app, argc, argv);
  dds::setup_logging("status", options.log_level);
  dds::Node node("agdds_status", options);

  if (!command.empty()) {
    dds::Client<msg::ServiceCommandRequest, msg::ServiceCommandReply> client(
        node, dds::topics::service_command_request(), dds::topics::service_command_reply());
    if (!client.wait_for_server(dds::Millis(5000))) {
      std::fprintf(stderr, "no service answers lifecycle commands on domain %d\n", node.domain_id());
      return 1;
    }
    msg::ServiceCommandRequest req;
    req.service_name(service);
    req.command(command == "ping" ? msg::COMMAND_PING : command == "describe" ? msg::COMMAND_DESCRIBE : msg::COMMAND_SHUTDOWN);
    auto r = client.call(req, dds::Millis(5000));
    if (!r) {
      std::fprintf(stderr, "%s\n", r.error.c_str());
      return 1;
    }
    std::printf("%s (%s): %s %s%s\n", r.reply->service_name().c_str(), r.reply->instance_id().c_str(),
                dds::to_string(r.reply->state()), dds::to_string(r.reply->reply().status()),
                r.reply->info().size() ? (std::string("\n") + r.reply->info().to_string()).c_str() : "");
    return r.ok() ? 0 : 1;
  }

  const std::vector<msg::ServiceStatus> latest =
      dds::heard_services(node, dds::Millis(static_cast<int64_t>(listen_s * 1000)));  // by service, then instance
  std::printf("| service | instance | state | uptime (s) | served | rejected | last error |\n|---|---|---|---:|---:|---:|---|\n");
  for (const msg::ServiceStatus& s : latest)
    std::printf("| %s | %s | %s | %.1f | %lu | %lu | %s |\n", s.service_name().c_str(), s.instance_id().c_str(),
                dds::to_string(s.state()), s.uptime_s(), (unsigned long)s.requests_served(),
                (unsigned long)s.requests_rejected(), s.last_error().c_str());
  if (latest.empty()) std::printf("(no service heard on domain %d within %.1f s)\n", node.domain_id(), listen_s);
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
