// The backward is the exact derivative of the forward: for a scalar loss L = sum(w .* image) over
// each rendered channel, the gradient of every parameter kind matches central finite differences
// of the double-precision renderer.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "agdds/splat/splat_renderer.hpp"
#include "splat_test_scenes.hpp"

namespace agdds::splat {
namespace {

enum class Channel { kRgb, kDepth, kAlpha, kTarget, kAll };
enum class Kind { kMean, kLogScale, kOpacityLogit, kColor, kTargetLogit };
constexpr Kind kKinds[] = {Kind::kMean, Kind::kLogScale, Kind::kOpacityLogit, Kind::kColor, Kind::kTargetLogit};

const char* name(Kind k) {
  switch (k) {
    case Kind::kMean: return "mean";
    case Kind::kLogScale: return "log_scale";
    case Kind::kOpacityLogit: return "opacity_logit";
    case Kind::kColor: return "color";
    case Kind::kTargetLogit: return "target_logit";
  }
  return "?";
}
int components(Kind k) { return k == Kind::kMean || k == Kind::kColor ? 3 : 1; }

template <typename Scalar>
Scalar& param(GaussianMapT<Scalar>& m, Kind k, int i, int c) {
  switch (k) {
    case Kind::kMean: return m.means(i, c);
    case Kind::kLogScale: return m.log_scales[i];
    case Kind::kOpacityLogit: return m.opacity_logits[i];
    case Kind::kColor: return m.colors(i, c);
    case Kind::kTargetLogit: return m.target_logits[i];
  }
  return m.log_scales[i];
}

/// Random weights on the chosen channel(s); the other channels are left empty (= zero gradient).
RenderImagesT<double> random_weights(Channel ch, int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RenderImagesT<double> g;
  g.width = w;
  g.height = h;
  const int n = w * h;
  auto fill = [&](std::vector<double>& v, int count) {
    v.resize(count);
    for (double& x : v) x = u(rng);
  };
  if (ch == Channel::kRgb || ch == Channel::kAll) fill(g.rgb, 3 * n);
  if (ch == Channel::kDepth || ch == Channel::kAll) fill(g.depth_m, n);
  if (ch == Channel::kAlpha || ch == Channel::kAll) fill(g.alpha, n);
  if (ch == Channel::kTarget || ch == Channel::kAll) fill(g.target, n);
  return g;
}

double weighted_sum(const RenderImagesT<double>& img, const RenderImagesT<double>& w) {
  auto dot = [](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (size_t i = 0; i < b.size(); ++i) s += a[i] * b[i];
    return s;
  };
  return dot(img.rgb, w.rgb) + dot(img.depth_m, w.depth_m) + dot(img.alpha, w.alpha) + dot(img.target, w.target);
}

/// Compares backward() with central differences for every parameter of `map`; returns the number
/// of parameters whose gradient is non-zero (to show the check is not vacuous).
int expect_gradients_match(const GaussianMapT<double>& map, const test::TestView& view, Channel ch, unsigned seed,
                           const std::string& label) {
  SplatRendererT<double> renderer(RenderSettings{1});
  const RenderImagesT<double> w = random_weights(ch, view.camera.width, view.camera.height, seed);
  RenderImagesT<double> img;
  renderer.render(map, view.camera, view.world_T_camera, img);
  GaussianGradientT<double> grad;
  renderer.backward(map, w, grad);

  const double eps = 1e-6;
  int nonzero = 0;
  GaussianMapT<double> probe = map;
  for (Kind k : kKinds)
    for (int i = 0; i < map.size(); ++i)
      for (int c = 0; c < components(k); ++c) {
        const double x0 = param(probe, k, i, c);
        param(probe, k, i, c) = x0 + eps;
        renderer.render(probe, view.camera, view.world_T_camera, img);
        const double lp = weighted_sum(img, w);
        param(probe, k, i, c) = x0 - eps;
        renderer.render(probe, view.camera, view.world_T_camera, img);
        const double lm = weighted_sum(img, w);
        param(probe, k, i, c) = x0;
        const double fd = (lp - lm) / (2 * eps);
        const double analytic = param(grad, k, i, c);
        EXPECT_NEAR(analytic, fd, 1e-6 * (1.0 + std::abs(fd)))
            << label << ": d/d " << name(k) << "[" << i << "][" << c << "]";
        if (std::abs(analytic) > 1e-8) ++nonzero;
      }
  return nonzero;
}

std::string channel_name(const ::testing::TestParamInfo<Channel>& info) {
  static const char* const kNames[] = {"Rgb", "Depth", "Alpha", "Target", "All"};
  return kNames[static_cast<int>(info.param)];
}

class GradientCheck : public ::testing::TestWithParam<Channel> {};

TEST_P(GradientCheck, EveryParameterKindMatchesCentralDifferences) {
  const test::TestView view = test::make_view(24, 24);
  for (unsigned seed : {1u, 2u, 3u}) {
    const GaussianMapT<double> map = test::random_cluster<double>(5, seed);
    const int nonzero = expect_gradients_match(map, view, GetParam(), 100 + seed, "seed " + std::to_string(seed));
    // Colours only reach rgb; everything else reaches every channel.
    EXPECT_GE(nonzero, GetParam() == Channel::kRgb || GetParam() == Channel::kAll ? 30 : 15);
  }
}

INSTANTIATE_TEST_SUITE_P(Channels, GradientCheck,
                         ::testing::Values(Channel::kRgb, Channel::kDepth, Channel::kAlpha, Channel::kTarget,
                                           Channel::kAll),
                         channel_name);

TEST(GradientCheck, ClampedJacobianOffScreenGaussianMatchesCentralDifferences) {
  // A wide Gaussian well outside the field of view (x/z beyond 1.3 tan(fov/2)) whose tail still
  // reaches into the image: the Jacobian uses the clamped x/z there.
  const test::TestView view = test::make_view(24, 24, {0.0, 0.0, 0.6});
  GaussianMapT<double> map = test::random_cluster<double>(3, 7);
  const double lim = 1.3 * 0.5 * view.camera.width / view.camera.fx;
  const Eigen::Vector3d p_cam(1.2 * lim * 0.6, 0.01, 0.6);
  map.means.row(0) = (view.world_T_camera * p_cam).transpose();
  map.log_scales[0] = std::log(0.12);
  map.opacity_logits[0] = 1.0;
  expect_gradients_match(map, view, Channel::kAll, 9, "clamped");
}

TEST(GradientCheck, GaussiansSpanningManyTilesMatchCentralDifferences) {
  // 40 x 40 px is 3 x 3 tiles; a large near Gaussian covers all of them, so its gradient is the
  // sum of nine per-tile slots.
  const test::TestView view = test::make_view(40, 40);
  GaussianMapT<double> map = test::random_cluster<double>(5, 17, 0.08, 0.02, 0.06);
  const Eigen::Vector3d p_cam(0.01, -0.02, 0.35);
  map.means.row(0) = (view.world_T_camera * p_cam).transpose();
  map.log_scales[0] = std::log(0.05);
  map.opacity_logits[0] = -0.5;
  expect_gradients_match(map, view, Channel::kAll, 23, "many tiles");
}

TEST(GradientCheck, FloatBackwardAgreesWithDouble) {
  const test::TestView view = test::make_view(40, 32);
  const GaussianMapT<double> map_d = test::random_cluster<double>(30, 11);
  const GaussianMapT<float> map_f = map_d.cast<float>();
  const RenderImagesT<double> w_d = random_weights(Channel::kAll, 40, 32, 5);
  RenderImagesT<float> w_f;
  w_f.width = 40;
  w_f.height = 32;
  w_f.rgb.assign(w_d.rgb.begin(), w_d.rgb.end());
  w_f.depth_m.assign(w_d.depth_m.begin(), w_d.depth_m.end());
  w_f.alpha.assign(w_d.alpha.begin(), w_d.alpha.end());
  w_f.target.assign(w_d.target.begin(), w_d.target.end());

  SplatRendererT<double> rd(RenderSettings{1});
  SplatRendererT<float> rf(RenderSettings{2});
  RenderImagesT<double> img_d;
  RenderImagesT<float> img_f;
  rd.render(map_d, view.camera, view.world_T_camera, img_d);
  rf.render(map_f, view.camera, view.world_T_camera, img_f);
  GaussianGradientT<double> g_d;
  GaussianGradientT<float> g_f;
  rd.backward(map_d, w_d, g_d);
  rf.backward(map_f, w_f, g_f);
  for (Kind k : kKinds) {
    double scale = 0;
    for (int i = 0; i < map_d.size(); ++i)
      for (int c = 0; c < components(k); ++c) scale = std::max(scale, std::abs(param(g_d, k, i, c)));
    ASSERT_GT(scale, 0.0) << name(k);
    for (int i = 0; i < map_d.size(); ++i)
      for (int c = 0; c < components(k); ++c)
        EXPECT_NEAR(param(g_f, k, i, c), param(g_d, k, i, c), 2e-4 * scale) << name(k) << "[" << i << "][" << c << "]";
  }
}

}  // namespace
}  // namespace agdds::splat
