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

/// What MapVersionStore::find_or_wait found of one requested version.
struct VersionLookup {
  std::optional<MapVersion> found;
  std::optional<std::uint64_t> newest;  ///< the newest version held at the end; none: no map of the episode
  bool waited = false;                  ///< it was not here and nothing newer was, so the call waited
  double waited_s = 0.0;
  /// Why it was not found, for an error reply: "no map of episode 'E' received[ within W s] (is mapping
  /// running?)" or "map version V of episode 'E' is not here[ within W s] (newest: N; only the newest K
  /// are kept)". `wait_s` is the wait the caller allowed (said only when the call waited).
  std::string reason(const std::string& episode, std::uint64_t version, double wait_s, std::size_t kept) const;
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
  /// Version `version` of `episode`. DDS does not order the map topic against a request topic, so a
  /// request may overtake its map: when the version is not here and nothing newer is, this waits up
  /// to `timeout` for it. A missing version older than the newest held was dropped (or never came)
  /// and is not waited for. One definition for every service that answers requests about a map.
  VersionLookup find_or_wait(const std::string& episode, std::uint64_t version, std::chrono::milliseconds timeout) const;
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
  std::optional<std::uint64_t> newest_locked(const std::string& episode) const;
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
