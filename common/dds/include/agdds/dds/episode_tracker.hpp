#pragma once
// The current episode as a service learns it from the episode topic (topics::episode_scene():
// arm_sim publishes the scene of every reset there). update() tells a new episode from a sample
// of the one already known (state samples are delivered again to late joiners and after
// rematching), so a service resets its episode state exactly once per scene reset.
// Thread-safe: update() runs on a DDS listener thread, the getters anywhere.

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "agdds/dds/topics.hpp"

namespace agdds::dds {

class EpisodeTracker {
 public:
  /// True when `scene` opens a new episode: a reset that made a scene (status OK, an episode id)
  /// and that differs from the current one (another reset request or another episode id).
  bool update(const msg::SceneDescription& scene) {
    if (scene.reply().status() != msg::STATUS_OK || scene.episode_id().size() == 0) return false;
    const std::string key = scene.reply().client_id().to_string() + "/" + std::to_string(scene.reply().request_id()) + "/" +
                            scene.episode_id().to_string();
    std::lock_guard<std::mutex> lock(mutex_);
    if (key == key_) return false;
    key_ = key;
    scene_ = scene;
    ++generation_;
    return true;
  }
  /// "" before the first episode.
  std::string episode_id() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return scene_ ? scene_->episode_id().to_string() : std::string();
  }
  std::optional<msg::SceneDescription> scene() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return scene_;
  }
  /// Counts the episodes seen: 0 before the first.
  std::uint64_t generation() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return generation_;
  }

 private:
  mutable std::mutex mutex_;
  std::string key_;
  std::optional<msg::SceneDescription> scene_;
  std::uint64_t generation_ = 0;
};

}  // namespace agdds::dds
