#pragma once
// Stage 1 of the splatting pipeline: project each 3D Gaussian to a 2D splat (pixel-space mean,
// conic, activated opacity/colour/target, pixel box), and its backward (dL/d splat -> dL/d map).
// Internal to agdds_splat.

#include <Eigen/Core>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/splat/gaussian_map.hpp"
#include "splat_types.hpp"

namespace agdds::splat::detail {

/// The camera in the scalar type of the renderer: intrinsics and camera_T_world.
template <typename Scalar>
struct CameraView {
  Eigen::Matrix<Scalar, 3, 3> camera_R_world;
  Eigen::Matrix<Scalar, 3, 1> camera_t_world;
  Scalar fx, fy, cx, cy, near_m;
  Scalar lim_x, lim_y;  ///< clamp of x/z and y/z in the Jacobian
  int width, height;
};

template <typename Scalar>
CameraView<Scalar> make_camera_view(const camera::PinholeCamera& camera, const geometry::Pose& world_T_camera);

/// Projects Gaussian i. Sets out.visible = false when it is behind the near plane, too
/// transparent to ever reach alpha 1/255, or entirely outside the image.
template <typename Scalar>
void project_gaussian(const GaussianMapT<Scalar>& map, int i, const CameraView<Scalar>& cam,
                      ProjectedSplat<Scalar>& out);

/// Backward of project_gaussian for a visible Gaussian i: writes row i of every member of grad.
template <typename Scalar>
void project_gaussian_backward(const GaussianMapT<Scalar>& map, int i, const CameraView<Scalar>& cam,
                               const SplatGradient<Scalar>& g, GaussianGradientT<Scalar>& grad);

/// The linear map from dL/d(mean_x, mean_y, conic_a, conic_b, conic_c, depth_m) of splat i to
/// dL/d(world mean of Gaussian i): column j is the world-mean gradient of a unit gradient on
/// quantity j. Used by the Fisher diagonal, which squares per-pixel mean gradients.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 6> mean_gradient_map(const GaussianMapT<Scalar>& map, int i, const CameraView<Scalar>& cam);

}  // namespace agdds::splat::detail
