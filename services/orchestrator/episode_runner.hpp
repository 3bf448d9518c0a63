#pragma once
// Runs one episode against the services over DDS: scene reset, the fixed views, then the stages
// whose services are running (mapping, grasp sampling, view selection, grasp execution), and
// writes a report with pictures into the run folder.

#include <string>

#include "agdds/dds/node.hpp"

namespace agdds::orchestrator {

struct EpisodeOptions {
  std::string episode_id = "episode-0";
  std::string scene_kind = "pile";  ///< pile, packed, single
  uint32_t seed = 0;
  uint32_t num_objects = 10;
  int fixed_views = 2;              ///< reference setting 2
  double view_radius_m = 0.40;
  double view_polar_deg = 35.0;
  std::string out_dir;              ///< report, pictures
  double service_timeout_s = 30.0;
  double mapping_timeout_s = 600.0;  ///< how long to wait for the map of the captured views
};

/// Runs the episode; prints progress lines; returns 0 when every stage that could run succeeded.
int run_episode(dds::Node& node, const EpisodeOptions& options);

}  // namespace agdds::orchestrator
