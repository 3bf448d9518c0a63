#pragma once
// Small random scenes shared by the splatting tests.

#include <random>
#include <string>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/splat/gaussian_map.hpp"
#include "agdds/splat/splat_renderer.hpp"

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

/// dL/d(image) weights uniform in [-1, 1] on every channel of a width x height image.
inline RenderImages random_weights(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  RenderImages w;
  w.resize_zero(width, height);
  for (auto* ch : {&w.rgb, &w.depth_m, &w.alpha, &w.target})
    for (float& x : *ch) x = u(rng);
  return w;
}

/// What one renderer made with `settings` computes for a view: the render, the gradient of
/// sum(w .* images) and the Fisher diagonal (colour weight 0.3).
struct FullPass {
  RenderImages img;
  GaussianGradient grad;
  FisherDiagonal fisher;
  std::string lane_path;
};

inline FullPass full_pass(const RenderSettings& settings, const GaussianMap& map, const TestView& view,
                          const RenderImages& w) {
  SplatRenderer r(settings);
  FullPass out;
  out.lane_path = r.lane_path();
  r.render(map, view.camera, view.world_T_camera, out.img);
  r.backward(map, w, out.grad);
  r.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{0.3}, out.fisher);
  return out;
}

}  // namespace agdds::splat::test
