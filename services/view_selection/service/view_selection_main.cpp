// view_selection_service: the next-best-view step (activegrasp / fisherrf / breyer / random / fixed)
// as a DDS service: maps, H_D, entropy gradients and depth frames in, ViewSelectReplies out.
#include <cmath>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/dds/shutdown.hpp"
#include "view_selection_adapter.hpp"

int main(int argc, char** argv) {
  agdds::dds::install_shutdown_signals();
  agdds::cli::App app{"view_selection: scores candidate camera views of the arm and returns the next best view over DDS"};
  agdds::dds::DdsOptions dds_options;
  agdds::dds::add_dds_cli_options(app, dds_options);
  agdds::view_selection::ViewSelectionServiceConfig config;
  config.urdf_path = AGDDS_DEFAULT_ARM_URDF;
  double hfov_deg = 90.0;
  app.add_option("--urdf", config.urdf_path, "the arm's robot model (arm_sim's)")->check(agdds::cli::ExistingFile);
  app.add_option("--threads", config.threads, "threads scoring candidates")->check(agdds::cli::Range(1, 64));
  app.add_option("--width", config.width, "H_v image width (px): mapping's training resolution")->check(agdds::cli::Range(8, 1024));
  app.add_option("--height", config.height, "H_v image height (px)")->check(agdds::cli::Range(8, 1024));
  app.add_option("--hfov-deg", hfov_deg, "H_v camera's horizontal field of view (arm_sim's camera: 90)")
      ->check(agdds::cli::Range(10.0, 150.0));
  app.add_option("--wait-s", config.wait_s, "how long a request waits for its map, H_D, gradient and depth views")
      ->check(agdds::cli::Range(0.0, 600.0));
  app.add_option("--max-reach", config.max_reach_m, "workspace radius around the arm's base (m), arm_sim's")
      ->check(agdds::cli::Range(0.1, 5.0));
  AGDDS_CLI_PARSE(app, argc, argv);
  agdds::dds::setup_logging("view_selection", dds_options.log_level);
  config.hfov_rad = hfov_deg * M_PI / 180.0;
  try {
    agdds::dds::ServiceRuntime runtime("view_selection", dds_options);
    agdds::view_selection::ViewSelectionAdapter adapter(runtime, config);
    return runtime.run();
  } catch (const std::exception& e) {
    spdlog::critical("view_selection failed to start: {}", e.what());
    return 1;
  }
}
