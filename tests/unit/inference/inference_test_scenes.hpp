#pragma once
// Synthetic scenes for the grasp model tests: a target blob around the centre and a table patch
// below it, and grasps that touch them (so that every kernel sees points).

#include <random>
#include <vector>

#include "agdds/grasp/gripper.hpp"
#include "agdds/grasp/se3_noise.hpp"
#include "agdds/inference/scene_points.hpp"

namespace agdds::inference::test {

/// Target: points on a 3 x 2 x 4 cm box surface around the origin; background: a 12 x 12 cm table
/// patch 2 cm below the target's bottom, both jittered by 1 mm.
inline ScenePoints synthetic_scene(int target_count, int background_count, unsigned seed = 3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> jitter(0.0, 0.001);
  ScenePoints s;
  s.centre_world = Eigen::Vector3d(0.5, 0.0, 0.05);
  s.target.resize(3, target_count);
  const Eigen::Vector3d half(0.015, 0.01, 0.02);
  for (int i = 0; i < target_count; ++i) {
    Eigen::Vector3d p(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
    const int face = i % 3;
    p(face) = (u(rng) > 0 ? 1.0 : -1.0) * half(face);
    s.target.col(i) = p + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
  }
  s.background.resize(3, background_count);
  for (int i = 0; i < background_count; ++i)
    s.background.col(i) = Eigen::Vector3d(0.06 * u(rng), 0.06 * u(rng), -0.04 + jitter(rng));
  return s;
}

/// Grasps around the target: approach roughly downwards or sideways, tcp within 2 cm of the centre.
inline std::vector<grasp::Pose> grasps_near_target(int count, unsigned seed = 4) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<grasp::Pose> out;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d approach = Eigen::Vector3d(0.5 * n(rng), 0.5 * n(rng), -1.0).normalized();
    grasp::Pose g = grasp::make_tcp_frame(0.01 * Eigen::Vector3d(n(rng), n(rng), n(rng)), approach,
                                          Eigen::Vector3d(n(rng), n(rng), n(rng)));
    out.push_back(g);
  }
  return out;
}

}  // namespace agdds::inference::test
