#pragma once
// The current episode as a service learns it from the episode topic (topics::episode_scene():
// arm_sim publishes the scene of every reset there). update() tells a new episode from a sample
// of the one already known (state samples are delivered again to late joiners and after
// rematching), so a service resets its episode state exactly once per scene reset. It also
// remembers the ids of the last kPastEpisodes episodes before the current one, so a late sample
// of an episode that is over can be told from one of an episode not announced yet.
// Thread-safe: update() runs on a DDS listener thread, the getters anywhere.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

#include "agdds/dds/topics.hpp"

namespace agdds::dds {

class EpisodeTracker {
 public:
  static constexpr std::size_t kPastEpisodes = 64;

  /// True when `scene` opens a new episode: a reset that made a scene (status OK, an episode id)
  /// and that differs from the current one (another reset request or another episode id).
  bool update(const msg::SceneDescription& scene) {
    if (scene.reply().status() != msg::STATUS_OK || scene.episode_id().size() == 0) return false;
    const std::string key = scene.reply().client_id().to_string() + "/" + std::to_string(scene.reply().request_id()) + "/" +
                            scene.episode_id().to_string();
    std::lock_guard<std::mutex> lock(mutex_);
    if (key == key_) return false;
    key_ = key;
    if (scene_ && scene_->episode_id() != scene.episode_id()) {
      past_.push_back(scene_->episode_id().to_string());
      if (past_.size() > kPastEpisodes) past_.pop_front();
    }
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
  /// True for the id of one of the last kPastEpisodes episodes before the current one (an id
  /// opened again later is current, not past).
  bool is_past(const std::string& episode_id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (scene_ && scene_->episode_id().to_string() == episode_id) return false;
    return std::find(past_.begin(), past_.end(), episode_id) != past_.end();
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
  std::deque<std::string> past_;  ///< oldest first
};

}  // namespace agdds::dds
