#pragma once
// Random grasps and noise on SE(3). Every function takes the generator explicitly, so a caller
// that gives each sample its own stream (sample_stream_seed) gets results that do not depend on
// how samples are spread over threads.

#include <cstdint>
#include <random>

#include "agdds/grasp/grasp_coordinates.hpp"

namespace agdds::grasp {

/// Seed of the independent stream `index` of a run seeded `seed` (splitmix64 of both).
std::uint64_t sample_stream_seed(std::uint64_t seed, std::uint64_t index);

/// Rotation uniform on SO(3) (Haar measure): a normalised 4-D standard normal as a quaternion.
Eigen::Matrix3d uniform_rotation(std::mt19937_64& rng);

/// g perturbed on SE(3): R <- so3_exp(sigma_rotation_rad * n_r) * R, t <- t + sigma_translation_m * n_t
/// with n_r, n_t standard normal in R^3 (the left tangent of apply_grasp_step).
/// Preconditions: both sigmas finite and >= 0 (std::invalid_argument otherwise).
Pose perturb_grasp(const Pose& g, double sigma_rotation_rad, double sigma_translation_m, std::mt19937_64& rng);

/// Standard normal vector of size 6 (helper of the sampler; same draws as six scalar draws).
Vector6d standard_normal6(std::mt19937_64& rng);

}  // namespace agdds::grasp
