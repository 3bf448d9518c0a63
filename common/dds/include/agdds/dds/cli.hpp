#pragma once
// The command-line flags every binary shares, and logging set-up.

#include "agdds/cli/cli.hpp"

#include "agdds/dds/profile.hpp"

namespace agdds::dds {

/// Adds --domain, --dds-profile and --log-level to `app`, writing into `options`.
void add_dds_cli_options(agdds::cli::App& app, DdsOptions& options);

/// Sets spdlog's level and a pattern that names the process ("[arm_sim] ...").
void setup_logging(const std::string& process_name, const std::string& level);

}  // namespace agdds::dds
