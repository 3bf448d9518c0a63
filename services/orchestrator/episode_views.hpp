#pragma once
// Camera poses of an episode, on a sphere around the target (method.md section 6). Azimuth 0
// points along world +x (away from the robot), polar angle 0 is straight above the centre.
// Every pose looks at the centre with the image x axis horizontal.

#include <random>
#include <vector>

#include "agdds/geometry/se3.hpp"

namespace agdds::orchestrator {

/// world_T_camera on the sphere of `radius_m` around `centre` at (polar, azimuth), looking at it.
geometry::Pose sphere_view(const Eigen::Vector3d& centre, double radius_m, double polar_rad, double azimuth_rad);

/// The fixed initial views: one per azimuth, all at the same radius and polar angle.
std::vector<geometry::Pose> fixed_views(const Eigen::Vector3d& centre, double radius_m, double polar_rad,
                                        const std::vector<double>& azimuths_rad);

/// Reference candidate views: radius U[0.3, 0.5] m, polar U[0, pi/3], azimuth U[pi/8, 15 pi/8].
std::vector<geometry::Pose> sample_candidate_views(const Eigen::Vector3d& centre, int count, std::mt19937& rng);

}  // namespace agdds::orchestrator
