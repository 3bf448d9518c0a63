#pragma once
// Camera poses of an episode on a sphere around the target (docs/method.md, episode and
// candidate views), shared by the orchestrator, view selection and the grasp dataset tool.
// Azimuth 0 points along world +x (away from the robot), polar angle 0 is straight above the
// centre. Every pose is an OpenCV optical frame looking at the centre with the image x axis
// horizontal.

#include <random>
#include <vector>

#include "agdds/geometry/se3.hpp"

namespace agdds::views {

/// world_T_camera on the sphere of `radius_m` around `centre` at (polar, azimuth), looking at it.
geometry::Pose sphere_view(const Eigen::Vector3d& centre, double radius_m, double polar_rad, double azimuth_rad);

/// One view per azimuth, all at the same radius and polar angle.
std::vector<geometry::Pose> fixed_views(const Eigen::Vector3d& centre, double radius_m, double polar_rad,
                                        const std::vector<double>& azimuths_rad);

/// The episode's initial views: `count` (>= 1) azimuths spread evenly from pi/2 to 3 pi/2 (the
/// robot's side of the target; one view: azimuth pi), at radius_m and polar_rad.
std::vector<geometry::Pose> episode_fixed_views(const Eigen::Vector3d& centre, int count, double radius_m,
                                                double polar_rad);

/// Reference candidate views: radius U[0.3, 0.5] m, polar U[0, pi/3], azimuth U[pi/8, 15 pi/8],
/// drawn in that order per view from `rng` (same rng state -> same views).
std::vector<geometry::Pose> sample_candidate_views(const Eigen::Vector3d& centre, int count, std::mt19937& rng);

}  // namespace agdds::views
