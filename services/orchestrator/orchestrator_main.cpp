// orchestrator: runs an active-grasp episode against the running services (see episode_runner.hpp).
#include <cstdio>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/shutdown.hpp"
#include "episode_runner.hpp"

int main(int argc, char** argv) {
  agdds::dds::install_shutdown_signals();
  CLI::App app{"Run an active-grasp episode across the services and write a report"};
  agdds::dds::DdsOptions dds_options;
  agdds::dds::add_dds_cli_options(app, dds_options);
  agdds::orchestrator::EpisodeOptions o;
  o.out_dir = "out/episode";
  app.add_option("--episode-id", o.episode_id);
  app.add_option("--scene", o.scene_kind, "pile, packed or single")->check(CLI::IsMember({"pile", "packed", "single"}));
  app.add_option("--seed", o.seed, "scene seed (same seed, same scene)");
  app.add_option("--objects", o.num_objects, "objects in the scene")->check(CLI::Range(1, 30));
  app.add_option("--fixed-views", o.fixed_views, "initial fixed views")->check(CLI::Range(1, 8));
  app.add_option("--out", o.out_dir, "folder for the report and pictures");
  app.add_option("--service-timeout-s", o.service_timeout_s, "how long to wait for a service to answer");
  app.add_option("--mapping-timeout-s", o.mapping_timeout_s, "how long to wait for the map of the captured views");
  CLI11_PARSE(app, argc, argv);
  agdds::dds::setup_logging("orchestrator", dds_options.log_level);
  try {
    agdds::dds::Node node("orchestrator", dds_options);
    return agdds::orchestrator::run_episode(node, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());
    return 1;
  }
}
