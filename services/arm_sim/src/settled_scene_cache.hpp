#pragma once
// Internal: settled scenes on disk, one JSON file per scene, so that a seed settles once per
// machine rather than once per process (a 10-object pile costs 10-40 s of CPU).

#include <cstdint>
#include <string>

#include "agdds/arm_sim/scene_generation.hpp"

namespace agdds::arm_sim {

/// Key of a scene before settling: its kind, seed, the options that shape it, every object's
/// shape, mass properties and drop pose, and kSettleVersion.
std::uint64_t settle_key(const Scene& unsettled, const SceneOptions& options);

/// Fills `scene` (drawn, not settled: same seed, options and key) with the cached settled poses,
/// removed objects and target, and `report` with the cached simulated time. False when the folder
/// has no valid entry for the key (report.cache_problem says why when a file was there but unusable).
bool load_settled_scene(const std::string& dir, std::uint64_t key, Scene& scene, SettleReport& report);

/// Writes the settled scene under its key (atomically: a reader never sees half a file). Failure
/// is only reported in report.cache_problem: the scene is still good.
void store_settled_scene(const std::string& dir, std::uint64_t key, const Scene& scene, SettleReport& report);

}  // namespace agdds::arm_sim
