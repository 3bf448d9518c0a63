#pragma once
// The maps of an episode as a consumer sees them: the mapping service publishes, per version, a
// FisherDiagonal (H_D) and then a GaussianMap with the same map_version. MapVersionStore joins the
// two by (episode, version), so a consumer asks for "the map of episode E that covers these views,
// with its H_D" instead of matching samples of two topics itself.
//
// Threads: add() from DDS listener threads (ServiceRuntime::subscribe callbacks or Readers), the
// queries from any thread; one mutex guards everything.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "agdds/msg/map.h"

namespace agdds::msg_convert {

/// One map version of an episode; `fisher` is empty until its FisherDiagonal arrived.
struct MapVersion {
  msg::GaussianMap map;
  std::optional<msg::FisherDiagonal> fisher;
};

class MapVersionStore {
 public:
  /// `keep_per_episode`: versions kept per episode (the oldest go first), >= 1. `max_episodes`:
  /// episodes kept, >= 1; a sample of a further episode drops the one that received nothing for
  /// longest (0 = no limit).
  explicit MapVersionStore(std::size_t keep_per_episode = 4, std::size_t max_episodes = 0)
      : keep_(keep_per_episode < 1 ? 1 : keep_per_episode), max_episodes_(max_episodes) {}

  void add(const msg::GaussianMap& map);
  void add(const msg::FisherDiagonal& fisher);
  /// Drops everything held of `episode`: a new scene reset under an id used before must not find
  /// the old scene's maps (a state topic delivers the last one again to a new reader).
  void forget(const std::string& episode);

  /// The newest version of `episode` that satisfies `accept` (all when none is given).
  std::optional<MapVersion> latest(const std::string& episode,
                                   const std::function<bool(const msg::GaussianMap&)>& accept = nullptr) const;
  /// Waits up to `timeout` for latest(episode, accept).
  std::optional<MapVersion> wait_latest(const std::string& episode, const std::function<bool(const msg::GaussianMap&)>& accept,
                                        std::chrono::milliseconds timeout) const;
  /// Waits up to `timeout` until version `version` of `episode` has its FisherDiagonal.
  std::optional<msg::FisherDiagonal> wait_fisher(const std::string& episode, std::uint64_t version,
                                                 std::chrono::milliseconds timeout) const;

  /// What is held (for DESCRIBE): per episode, its versions in increasing order, each with
  /// whether its map and its FisherDiagonal are here.
  struct Held {
    std::uint64_t version = 0;
    bool map = false;
    bool fisher = false;
  };
  std::map<std::string, std::vector<Held>> held() const;

 private:
  struct Entry {
    std::optional<msg::GaussianMap> map;
    std::optional<msg::FisherDiagonal> fisher;
  };
  struct Episode {
    std::map<std::uint64_t, Entry> versions;
    std::uint64_t last_added = 0;  ///< add_count_ at its latest sample
  };
  void trim(std::map<std::uint64_t, Entry>& versions) const;  // mutex held
  Episode& episode_for_add(const std::string& episode);        // mutex held
  std::optional<MapVersion> latest_locked(const std::string& episode,
                                          const std::function<bool(const msg::GaussianMap&)>& accept) const;

  const std::size_t keep_;
  const std::size_t max_episodes_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::uint64_t add_count_ = 0;
  std::map<std::string, Episode> episodes_;
};

}  // namespace agdds::msg_convert
