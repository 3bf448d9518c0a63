#include "agdds/msg_convert/map_versions.hpp"

#include <sstream>

namespace agdds::msg_convert {

void MapVersionStore::trim(std::map<std::uint64_t, Entry>& versions) const {
  while (versions.size() > keep_) versions.erase(versions.begin());  // the oldest (a late old sample too)
}

MapVersionStore::Episode& MapVersionStore::episode_for_add(const std::string& episode) {
  if (max_episodes_ > 0 && !episodes_.count(episode)) {
    while (episodes_.size() >= max_episodes_) {
      auto stalest = episodes_.begin();
      for (auto e = episodes_.begin(); e != episodes_.end(); ++e)
        if (e->second.last_added < stalest->second.last_added) stalest = e;
      episodes_.erase(stalest);
    }
  }
  Episode& e = episodes_[episode];
  e.last_added = ++add_count_;
  return e;
}

void MapVersionStore::add(const msg::GaussianMap& map) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& versions = episode_for_add(map.episode_id().to_string()).versions;
    versions[map.map_version()].map = map;
    trim(versions);
  }
  cv_.notify_all();
}

void MapVersionStore::forget(const std::string& episode) {
  std::lock_guard<std::mutex> lock(mutex_);
  episodes_.erase(episode);
}

void MapVersionStore::add(const msg::FisherDiagonal& fisher) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& versions = episode_for_add(fisher.episode_id().to_string()).versions;
    versions[fisher.map_version()].fisher = fisher;
    trim(versions);
  }
  cv_.notify_all();
}

std::optional<MapVersion> MapVersionStore::latest_locked(const std::string& episode,
                                                         const std::function<bool(const msg::GaussianMap&)>& accept) const {
  const auto it = episodes_.find(episode);
  if (it == episodes_.end()) return std::nullopt;
  for (auto v = it->second.versions.rbegin(); v != it->second.versions.rend(); ++v)
    if (v->second.map && (!accept || accept(*v->second.map))) return MapVersion{*v->second.map, v->second.fisher};
  return std::nullopt;
}

std::optional<MapVersion> MapVersionStore::latest(const std::string& episode,
                                                  const std::function<bool(const msg::GaussianMap&)>& accept) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_locked(episode, accept);
}

std::optional<MapVersion> MapVersionStore::wait_latest(const std::string& episode,
                                                       const std::function<bool(const msg::GaussianMap&)>& accept,
                                                       std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<MapVersion> found;
  cv_.wait_for(lock, timeout, [&] { return (found = latest_locked(episode, accept)).has_value(); });
  return found;
}

std::optional<std::uint64_t> MapVersionStore::newest_locked(const std::string& episode) const {
  const auto it = episodes_.find(episode);
  if (it == episodes_.end()) return std::nullopt;
  for (auto v = it->second.versions.rbegin(); v != it->second.versions.rend(); ++v)
    if (v->second.map) return v->first;
  return std::nullopt;
}

VersionLookup MapVersionStore::find_or_wait(const std::string& episode, std::uint64_t version,
                                            std::chrono::milliseconds timeout) const {
  const auto exact = [&](const msg::GaussianMap& m) { return m.map_version() == version; };
  std::unique_lock<std::mutex> lock(mutex_);
  VersionLookup out;
  out.found = latest_locked(episode, exact);
  const auto newest = newest_locked(episode);
  if (!out.found && (!newest || *newest < version)) {
    out.waited = true;
    const auto t0 = std::chrono::steady_clock::now();
    cv_.wait_for(lock, timeout, [&] { return (out.found = latest_locked(episode, exact)).has_value(); });
    out.waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  out.newest = newest_locked(episode);
  return out;
}

std::string VersionLookup::reason(const std::string& episode, std::uint64_t version, double wait_s,
                                  std::size_t kept) const {
  if (found) return {};
  std::ostringstream out;  // default float formatting: "2 s", "0.02 s"
  if (!newest) {
    out << "no map of episode '" << episode << "' received";
    if (waited) out << " within " << wait_s << " s";
    out << " (is mapping running?)";
  } else {
    out << "map version " << version << " of episode '" << episode << "' is not here";
    if (waited) out << " within " << wait_s << " s";
    out << " (newest: " << *newest << "; only the newest " << kept << " are kept)";
  }
  return out.str();
}

std::optional<msg::FisherDiagonal> MapVersionStore::wait_fisher(const std::string& episode, std::uint64_t version,
                                                                std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<msg::FisherDiagonal> found;
  cv_.wait_for(lock, timeout, [&] {
    const auto e = episodes_.find(episode);
    if (e == episodes_.end()) return false;
    const auto v = e->second.versions.find(version);
    if (v == e->second.versions.end() || !v->second.fisher) return false;
    found = v->second.fisher;
    return true;
  });
  return found;
}

std::map<std::string, std::vector<MapVersionStore::Held>> MapVersionStore::held() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::vector<Held>> out;
  for (const auto& [episode, e] : episodes_)
    for (const auto& [version, entry] : e.versions) out[episode].push_back({version, entry.map.has_value(), entry.fisher.has_value()});
  return out;
}

}  // namespace agdds::msg_convert
