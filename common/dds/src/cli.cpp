#include "agdds/dds/cli.hpp"

#include <spdlog/spdlog.h>

namespace agdds::dds {

void add_dds_cli_options(agdds::cli::App& app, DdsOptions& options) {
  app.add_option_function<int>(
         "--domain", [&options](int d) { options.domain_id = d; },
         std::string("DDS domain id 0..") + std::to_string(kMaxDomainId) + " (default: $" + kDomainEnv + ", else 0)")
      ->check(agdds::cli::Range(0, kMaxDomainId));
  app.add_option("--dds-profile", options.profile_file,
                 std::string("Fast DDS XML profile file defining participant profile '") + kParticipantProfile +
                     "' (default: $" + kProfileEnv + ", else the built-in loopback-only profile)")
      ->check(agdds::cli::ExistingFile);
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->check(agdds::cli::IsMember({"trace", "debug", "info", "warn", "error"}));
}

void setup_logging(const std::string& process_name, const std::string& level) {
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("%H:%M:%S.%e [" + process_name + "] %^%l%$ %v");
}

}  // namespace agdds::dds
