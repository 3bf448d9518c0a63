// arm_sim_service: the simulated arm, scene and wrist camera as a DDS service.
#include <cmath>

#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/dds/cli.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/dds/shutdown.hpp"
#include "arm_sim_adapter.hpp"

int main(int argc, char** argv) {
  agdds::dds::install_shutdown_signals();
  agdds::cli::App app{"arm_sim: Simbody arm, seeded tabletop scenes and a wrist RGB-D camera over DDS"};
  agdds::dds::DdsOptions dds_options;
  agdds::dds::add_dds_cli_options(app, dds_options);
  agdds::arm_sim::WorldConfig config;
  config.urdf_path = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
  int width = 320, height = 240;
  double hfov_deg = 90.0;
  app.add_option("--urdf", config.urdf_path, "robot model")->check(agdds::cli::ExistingFile);
  app.add_option("--width", width, "camera image width (px)")->check(agdds::cli::Range(8, 1024));
  app.add_option("--height", height, "camera image height (px)")->check(agdds::cli::Range(8, 1024));
  app.add_option("--hfov-deg", hfov_deg, "horizontal field of view")->check(agdds::cli::Range(10.0, 150.0));
  app.add_option("--depth-noise", config.depth_noise.std_at_1m_m, "depth noise std at 1 m (m), grows with z^2");
  app.add_flag("!--no-robot-in-view", config.render_robot, "do not draw the arm in its own images");
  app.add_option("--scene-cache", config.scene_cache_size, "settled scenes kept in memory for a reset to the same seed (0: none)");
  std::string cache_dir = agdds::arm_sim::default_scene_cache_dir();
  app.add_option("--scene-cache-dir", cache_dir,
                 "folder of settled scenes shared by every process on this machine ('off': settle every time; default "
                 "$AGDDS_SCENE_CACHE, else ~/.cache/agdds/scenes)")
      ->capture_default_str();
  AGDDS_CLI_PARSE(app, argc, argv);
  config.scene_cache_dir = cache_dir == "off" ? std::string() : cache_dir;
  agdds::dds::setup_logging("arm_sim", dds_options.log_level);
  config.camera = agdds::camera::PinholeCamera::from_horizontal_fov(width, height, hfov_deg * M_PI / 180.0);
  // SIGINT/SIGTERM or a SHUTDOWN command during settling ends the reset, so the service stops in
  // well under a second instead of finishing a pile first.
  config.cancelled = [] { return agdds::dds::shutdown_requested(); };
  try {
    agdds::dds::ServiceRuntime runtime("arm_sim", dds_options);
    agdds::arm_sim::ArmSimAdapter adapter(runtime, config);
    return runtime.run();
  } catch (const std::exception& e) {
    spdlog::critical("arm_sim failed to start: {}", e.what());
    return 1;
  }
}
