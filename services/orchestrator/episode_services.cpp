#include "episode_services.hpp"

#include "agdds/dds/time.hpp"

namespace agdds::orchestrator {

EpisodeServices::EpisodeServices(dds::Node& node, const ServiceTimeouts& timeouts)
    : node_(node),
      timeouts_(timeouts),
      arm_sim_(node, timeouts),
      mapping_(node, timeouts),
      inference_(node, timeouts),
      views_(node, timeouts),
      results_(node, dds::topics::episode_result()) {}

Expected<msg::SceneDescription> EpisodeServices::reset_scene(const msg::SceneResetRequest& request) {
  const double asked_s = dds::to_seconds(dds::now_stamp());
  Expected<msg::SceneDescription> d = arm_sim_.reset_scene(request);
  // Mapping's last map reaches a new reader when it matches, however late: stamped before the
  // reset was asked for, it is of the older scene.
  if (d) mapping_.scene_reset(request.episode_id().to_string(), asked_s);
  return d;
}

}  // namespace agdds::orchestrator
