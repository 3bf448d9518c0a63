#pragma once
// Seeded antipodal grasp candidates around one object of a scene, for labelling by grasp trials.
// No physics here: surface points of the object's mesh are paired with the point where a ray
// through the object leaves it again; a pair whose surface normals lie within a friction-cone-like
// tolerance of the closing line becomes a parallel-jaw grasp (closing axis x along the pair,
// approach axis z perpendicular to it, from above).

#include <cstdint>
#include <vector>

#include "agdds/arm_sim/scene.hpp"

namespace agdds::arm_sim {

struct GraspSamplingOptions {
  int count = 64;                      ///< candidates wanted
  std::uint64_t seed = 0;              ///< same seed, scene and options -> identical candidates
  double min_width_m = 0.004;          ///< object thickness between the contacts
  double max_width_m = 0.075;          ///< below the 8 cm stroke
  double antipodal_tolerance_rad = 0.35;  ///< normals vs closing line at both contacts
  double max_ray_tilt_rad = 0.2;       ///< the ray leaves the first point within this of -normal
  double max_approach_tilt_rad = 1.2;  ///< approach axis within this of straight down
  /// tcp offset from the contact midpoint along the approach (the pads reach 9 mm beyond the tcp);
  /// deep grasps near the table are pulled back until the pads clear it.
  double depth_min_m = -0.01;
  double depth_max_m = 0.02;
  /// The fingers' pads (tcp frame: x from the midpoint at half the width, z in [pad_z_min, pad_z_max])
  /// must stay this far above the table top, else the candidate is discarded.
  double table_clearance_m = 0.003;
  double pad_z_max_m = 0.009;          ///< fingertip beyond the tcp along the approach (panda_like)
  double pad_thickness_m = 0.012;
  double pad_half_depth_m = 0.01;      ///< half of the pad's extent along y
  int max_attempts_per_candidate = 200;
};

struct SampledGrasp {
  Pose world_T_tcp = Pose::Identity();  ///< approach z, closing x
  double width_m = 0.0;                 ///< distance between the two contact points
  Eigen::Vector3d contact_a = Eigen::Vector3d::Zero(), contact_b = Eigen::Vector3d::Zero();  ///< world
};

/// Up to options.count candidates on object `object_id` (fewer when the attempts run out).
/// Throws std::out_of_range for an unknown id and std::invalid_argument for inconsistent options.
std::vector<SampledGrasp> sample_antipodal_grasps(const Scene& scene, int object_id, const GraspSamplingOptions& options = {});

}  // namespace agdds::arm_sim
