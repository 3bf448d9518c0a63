#pragma once
// Coordinates of a grasp g = world_T_tcp (or centre_T_tcp) in R^6, and the one tangent step that
// the Langevin sampler, the model's pose gradient and training share (docs/method.md, grasp model).
//
// Order everywhere: translation first, rotation last, as in geometry::se3_exp. Translations are
// multiplied by `translation_scale` (the reference works in x8 units: 1 unit = 12.5 cm), so that one
// unit of translation and one radian of rotation weigh about the same for the sampler's noise.

#include <Eigen/Core>

#include "agdds/geometry/se3.hpp"

namespace agdds::grasp {

using Pose = geometry::Pose;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Reference translation scale of the grasp coordinates (points and grasps x8).
constexpr double kReferenceTranslationScale = 8.0;

/// se(3) logarithm (v, omega) of g with v multiplied by translation_scale.
/// Precondition: translation_scale > 0 (std::invalid_argument otherwise).
Vector6d se3_log_scaled(const Pose& g, double translation_scale = kReferenceTranslationScale);
/// Inverse of se3_log_scaled.
Pose se3_exp_scaled(const Vector6d& xi, double translation_scale = kReferenceTranslationScale);

/// Grasp coordinates of the reference (product chart of SO(3) x R^3, SE(3)-DiF's "SO3_R3"):
/// x = (translation_scale * t, so3_log(R)). The translation does not couple with the rotation,
/// which is what the sampler's step below integrates.
Vector6d grasp_log(const Pose& g, double translation_scale = kReferenceTranslationScale);
/// Inverse of grasp_log.
Pose grasp_exp(const Vector6d& x, double translation_scale = kReferenceTranslationScale);

/// The tangent step delta = (delta_t in scaled units, delta_rot in rad) applied to g:
///   R <- so3_exp(delta_rot) * R   (left: a rotation about the tcp position, axis in the parent frame)
///   t <- t + delta_t / translation_scale.
/// A gradient with respect to this step (the "grasp tangent") is (dE/dt_m / translation_scale,
/// dE/d delta_rot) where dE/dt_m is the gradient with respect to the translation in metres.
Pose apply_grasp_step(const Pose& g, const Vector6d& delta, double translation_scale = kReferenceTranslationScale);

/// Converts a pose gradient in metres (dE/dt_m, dE/d delta_rot) to the scaled grasp tangent.
Vector6d to_scaled_tangent(const Vector6d& gradient_m, double translation_scale = kReferenceTranslationScale);

}  // namespace agdds::grasp
