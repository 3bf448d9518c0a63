#pragma once
// A tabletop scene: objects with poses on a table, one of them the target. World frame: table top
// at z = table.top_z_m (0), robot base at the origin, x away from the robot.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "agdds/arm_sim/object_library.hpp"
#include "agdds/geometry/se3.hpp"

namespace agdds::arm_sim {

using geometry::Pose;

struct Table {
  double top_z_m = 0.0;
  Eigen::Vector2d min_xy_m{-0.25, -0.6};
  Eigen::Vector2d max_xy_m{0.95, 0.6};
  double thickness_m = 0.05;
};

struct SceneObject {
  int id = 0;  ///< unique within the scene, >= 0
  ObjectModel model;
  Pose world_T_object = Pose::Identity();
};

struct Scene {
  std::uint64_t seed = 0;
  std::string kind;  ///< "pile", "packed", or what the caller built
  Table table;
  Eigen::Vector3d workspace_centre_m{0.5, 0.0, 0.0};  ///< on the table top
  std::vector<SceneObject> objects;
  int target_id = -1;  ///< id of the target object, -1 when the scene is empty

  /// The object with that id; throws std::out_of_range when there is none.
  const SceneObject& object(int id) const;
  /// FNV-1a over ids, families and the exact bits of every pose: equal hashes mean identical poses.
  std::uint64_t pose_hash() const;
};

}  // namespace agdds::arm_sim
