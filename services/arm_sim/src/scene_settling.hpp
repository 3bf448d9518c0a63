#pragma once
// Internal: lets objects come to rest on the table in Simbody (mesh contact, CPodes).

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "agdds/arm_sim/scene.hpp"

namespace agdds::arm_sim {

/// Version of the settling code for the settled-scene cache: change it with anything that moves
/// resting poses (this file's integrator settings, damping, rest test; contact_model.hpp's
/// constants and surfaces; the object bodies), so that no cached pose of the old code is reused.
inline constexpr const char* kSettleVersion = "settle-1 (CPodes BDF 1e-2, 10 ms steps, damping 0.04, EF contact 1e6 Pa)";

struct SettleOptions {
  bool walls = false;  ///< four vertical walls around [wall_min, wall_max] (a box without lid)
  Eigen::Vector2d wall_min_xy{0, 0}, wall_max_xy{0, 0};
  double max_time_s = 1.0;
  double min_time_s = 0.2;
  double rest_speed_mps = 0.02;  ///< every surface point slower than this: at rest
  std::function<bool()> cancelled;  ///< polled every 0.05 s simulated: true throws SceneCancelled
};

/// Simulates the objects from their current poses (at rest velocity) and writes the settled poses
/// back. Returns the simulated time. Throws SceneCancelled when options.cancelled says so.
double settle_objects(std::vector<SceneObject>& objects, const Table& table, const SettleOptions& options);

}  // namespace agdds::arm_sim
