// mapping_service: fits the 3DGS map of each episode after every new view and publishes it with
// its Fisher diagonal H_D (method.md sections 1-2).
#include <cstdio>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/dds/shutdown.hpp"
#include "mapping_adapter.hpp"

int main(int argc, char** argv) {
  agdds::dds::install_shutdown_signals();
  agdds::cli::App app{"mapping: CPU 3D Gaussian splatting fitted after each RGB-D view, with H_D, over DDS"};
  agdds::dds::DdsOptions dds_options;
  agdds::dds::add_dds_cli_options(app, dds_options);
  agdds::mapping::MappingServiceConfig config;
  auto& s = config.session;
  s.trainer.thread_count = 2;
  app.add_option("--min-views", s.min_views, "training starts once this many views exist")->check(agdds::cli::Range(1, 1000));
  app.add_option("--steps-per-view", s.steps_per_view, "training steps after each new view")->check(agdds::cli::Range(0, 1000000));
  app.add_option("--progress-every", s.progress_every, "steps between progress messages")->check(agdds::cli::Range(1, 100000));
  app.add_option("--threads", s.trainer.thread_count, "renderer and loss threads")->check(agdds::cli::Range(1, 64));
  app.add_option("--voxel-m", s.init.voxel_size_m, "initialisation voxel size (m)")->check(agdds::cli::Range(0.0005, 0.2));
  app.add_option("--seed", s.trainer.seed, "training seed (frame order)");
  app.add_option("--downsample", config.conversion.downsample, "train at 1/N of the camera resolution")
      ->check(agdds::cli::Range(1, 16));
  app.add_flag("!--keep-robot-pixels", config.conversion.ignore_robot,
               "train on the robot's own pixels too (by default they are ignored)");
  app.add_option("--opacity-reset-at", s.opacity_reset_at,
                 "lower every opacity to 0.01 after this many steps of each view's fit (3DGS's opacity reset; "
                 "docs/mapping.md); 0: never (the default)")
      ->check(agdds::cli::Range(0, 1000000));
  app.add_option("--export-dir", config.export_dir, "write a PNG (camera vs map per view) and a 3DGS .ply of every map version here");
  AGDDS_CLI_PARSE(app, argc, argv);
  if (const std::string why = s.validate(); !why.empty()) {
    std::fprintf(stderr, "mapping: %s\n", why.c_str());
    return 2;
  }
  agdds::dds::setup_logging("mapping", dds_options.log_level);
  try {
    agdds::dds::ServiceRuntime runtime("mapping", dds_options);
    agdds::mapping::MappingAdapter adapter(runtime, config);
    return runtime.run();
  } catch (const std::exception& e) {
    spdlog::critical("mapping failed to start: {}", e.what());
    return 1;
  }
}
