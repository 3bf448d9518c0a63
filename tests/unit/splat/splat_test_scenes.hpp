#pragma once
// Small random scenes shared by the splatting tests.

#include <random>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/splat/gaussian_map.hpp"

namespace agdds::splat::test {

/// A camera at `eye` looking at the origin, with a 60 degree horizontal field of view.
struct TestView {
  camera::PinholeCamera camera;
  geometry::Pose world_T_camera;
};

inline TestView make_view(int width, int height, const Eigen::Vector3d& eye = {0.25, -0.15, 0.55}) {
  TestView v;
  v.camera = camera::PinholeCamera::from_horizontal_fov(width, height, 60.0 * M_PI / 180.0);
  v.world_T_camera = geometry::look_at(eye, Eigen::Vector3d::Zero());
  return v;
}

/// n Gaussians scattered within `spread_m` of the origin, sized to cover a few pixels of a small
/// image, with opacities well inside (1/255, 0.99) so finite differences see no clamp.
template <typename Scalar>
GaussianMapT<Scalar> random_cluster(int n, unsigned seed, double spread_m = 0.06, double min_scale_m = 0.02,
                                    double max_scale_m = 0.05) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> scale(std::log(min_scale_m), std::log(max_scale_m));
  GaussianMapT<Scalar> m;
  m.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) m.means(i, k) = Scalar(spread_m * u(rng));
    m.log_scales[i] = Scalar(scale(rng));
    m.opacity_logits[i] = Scalar(0.2 + 1.0 * u(rng));  // opacity in about [0.3, 0.77]
    for (int k = 0; k < 3; ++k) m.colors(i, k) = Scalar(1.2 * u(rng));
    m.target_logits[i] = Scalar(2.0 * u(rng));
  }
  return m;
}

}  // namespace agdds::splat::test
