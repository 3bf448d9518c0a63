// Given simple scenes with known answers, the forward render produces them.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "agdds/splat/splat_renderer.hpp"

namespace agdds::splat {
namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// An odd-sized image so the optical axis (cx = width / 2) passes through the centre of pixel 16.
constexpr int kSize = 33;
constexpr int kCentre = 16;

camera::PinholeCamera centred_camera() { return camera::PinholeCamera::from_horizontal_fov(kSize, kSize, 1.0); }

GaussianMapT<double> one_gaussian(double z_m, double scale_m, double opacity_logit, Eigen::Vector3d f_dc,
                                  double target_logit) {
  GaussianMapT<double> m;
  m.resize(1);
  m.means.row(0) << 0.0, 0.0, z_m;
  m.log_scales[0] = std::log(scale_m);
  m.opacity_logits[0] = opacity_logit;
  m.colors.row(0) = f_dc.transpose();
  m.target_logits[0] = target_logit;
  return m;
}

TEST(ForwardRender, SingleGaussianStraightAheadGivesItsValuesAtTheCentrePixel) {
  const camera::PinholeCamera cam = centred_camera();
  const GaussianMapT<double> map = one_gaussian(0.8, 0.01, 0.4, {0.5, -1.0, 1.5}, -0.7);
  SplatRendererT<double> renderer(RenderSettings{1});
  RenderImagesT<double> img;
  renderer.render(map, cam, geometry::Pose::Identity(), img);

  const int q = kCentre * kSize + kCentre;
  const double a = sigmoid(0.4);  // the Gaussian peaks exactly at the pixel centre
  EXPECT_NEAR(img.alpha[q], a, 1e-12);
  EXPECT_NEAR(img.depth_m[q], 0.8, 1e-12);
  EXPECT_NEAR(img.rgb[3 * q + 0], a * (0.5 + kShC0 * 0.5), 1e-12);
  EXPECT_NEAR(img.rgb[3 * q + 1], a * (0.5 - kShC0 * 1.0), 1e-12);
  EXPECT_NEAR(img.rgb[3 * q + 2], a * (0.5 + kShC0 * 1.5), 1e-12);
  EXPECT_NEAR(img.target[q], a * sigmoid(-0.7), 1e-12);

  // One pixel to the right: d = (1, 0) px, 2D variance s^2 fx^2 / z^2 + 0.3 on the axis.
  const double var_px2 = 0.01 * 0.01 * cam.fx * cam.fx / (0.8 * 0.8) + 0.3;
  const double a_right = a * std::exp(-0.5 / var_px2);
  EXPECT_NEAR(img.alpha[q + 1], a_right, 1e-12);
  EXPECT_NEAR(img.depth_m[q + 1], 0.8, 1e-12);
  // Far from the splat nothing is drawn and depth is 0 where alpha is 0.
  EXPECT_EQ(img.alpha[0], 0.0);
  EXPECT_EQ(img.depth_m[0], 0.0);
}

TEST(ForwardRender, TwoGaussiansCompositeFrontToBackWhateverTheirIndexOrder) {
  const camera::PinholeCamera cam = centred_camera();
  GaussianMapT<double> map;
  map.resize(2);
  // Index 0 is the far one, so the renderer must sort by depth.
  map.means.row(0) << 0.0, 0.0, 1.2;
  map.means.row(1) << 0.0, 0.0, 0.6;
  map.log_scales << std::log(0.02), std::log(0.01);
  map.opacity_logits << 1.0, -0.3;
  map.colors.row(0) << 1.0, 1.0, 1.0;
  map.colors.row(1) << -1.0, -1.0, -1.0;
  map.target_logits << 3.0, -3.0;
  SplatRendererT<double> renderer(RenderSettings{1});
  RenderImagesT<double> img;
  renderer.render(map, cam, geometry::Pose::Identity(), img);

  const int q = kCentre * kSize + kCentre;
  const double a_front = sigmoid(-0.3), a_back = sigmoid(1.0);
  const double w_front = a_front, w_back = a_back * (1 - a_front);
  EXPECT_NEAR(img.alpha[q], w_front + w_back, 1e-12);
  EXPECT_NEAR(img.depth_m[q], (0.6 * w_front + 1.2 * w_back) / (w_front + w_back), 1e-12);
  EXPECT_NEAR(img.rgb[3 * q], (0.5 - kShC0) * w_front + (0.5 + kShC0) * w_back, 1e-12);
  EXPECT_NEAR(img.target[q], sigmoid(-3.0) * w_front + sigmoid(3.0) * w_back, 1e-12);
}

TEST(ForwardRender, OpaqueStackStopsOnceTransmittanceIsBelowTheThreshold) {
  const camera::PinholeCamera cam = centred_camera();
  GaussianMapT<double> map;
  const int n = 6;
  map.set_zero(n);
  for (int i = 0; i < n; ++i) {
    map.means.row(i) << 0.0, 0.0, 0.5 + 0.1 * i;
    map.log_scales[i] = std::log(0.02);
    map.opacity_logits[i] = std::log(0.97 / 0.03);  // at the centre T = 0.03, 9e-4, 2.7e-5, ...
  }
  SplatRendererT<double> renderer(RenderSettings{1});
  RenderImagesT<double> img;
  renderer.render(map, cam, geometry::Pose::Identity(), img);
  const int q = kCentre * kSize + kCentre;
  // The third splat takes T below 1e-4 and is the last one composited.
  const double a = 0.97, w0 = a, w1 = a * (1 - a), w2 = a * (1 - a) * (1 - a);
  EXPECT_NEAR(img.alpha[q], w0 + w1 + w2, 1e-12);
  EXPECT_NEAR(img.depth_m[q], (0.5 * w0 + 0.6 * w1 + 0.7 * w2) / (w0 + w1 + w2), 1e-12);
}

TEST(ForwardRender, GaussiansBehindTheNearPlaneAreCulled) {
  const camera::PinholeCamera cam = centred_camera();
  GaussianMapT<double> map = one_gaussian(-0.5, 0.05, 3.0, {0, 0, 0}, 0.0);
  SplatRendererT<double> renderer(RenderSettings{1});
  RenderImagesT<double> img;
  renderer.render(map, cam, geometry::Pose::Identity(), img);
  for (double a : img.alpha) ASSERT_EQ(a, 0.0);
  map.means(0, 2) = 0.5 * cam.near_m;
  renderer.render(map, cam, geometry::Pose::Identity(), img);
  for (double a : img.alpha) ASSERT_EQ(a, 0.0);
  EXPECT_EQ(renderer.last_blend_count(), 0);
}

TEST(ForwardRender, CameraPoseMovesTheImageConsistently) {
  // Moving the camera by +dx along world x moves the image of a point at depth z by fx dx / z px to the left.
  const camera::PinholeCamera cam = centred_camera();
  const GaussianMapT<double> map = one_gaussian(1.0, 0.01, 2.0, {0, 0, 0}, 0.0);
  geometry::Pose moved = geometry::Pose::Identity();
  moved.translation() << 3.0 / cam.fx, 0.0, 0.0;  // 3 px at z = 1 m
  SplatRendererT<double> renderer(RenderSettings{1});
  RenderImagesT<double> img;
  renderer.render(map, cam, moved, img);
  const int q = kCentre * kSize + (kCentre - 3);
  EXPECT_NEAR(img.alpha[q], sigmoid(2.0), 1e-12);
}

TEST(ForwardRender, InvalidInputsAreRejectedLoudly) {
  SplatRendererT<float> renderer;
  RenderImagesT<float> img;
  GaussianMapT<float> map;
  map.resize(2);
  map.means.setZero();
  map.log_scales.setZero();
  map.opacity_logits.setZero();
  map.colors.setZero();
  map.target_logits.resize(1);  // inconsistent
  map.target_logits.setZero();
  EXPECT_THROW(renderer.render(map, centred_camera(), geometry::Pose::Identity(), img), std::invalid_argument);
  map.target_logits.setZero(2);
  camera::PinholeCamera bad = centred_camera();
  bad.fx = 0;
  EXPECT_THROW(renderer.render(map, bad, geometry::Pose::Identity(), img), std::invalid_argument);
  EXPECT_THROW(renderer.render(map, camera::PinholeCamera{}, geometry::Pose::Identity(), img), std::invalid_argument);
  GaussianGradientT<float> grad;
  EXPECT_THROW(renderer.backward(map, img, grad), std::invalid_argument);  // no render yet
  renderer.render(map, centred_camera(), geometry::Pose::Identity(), img);
  EXPECT_THROW(renderer.render(map, bad, geometry::Pose::Identity(), img), std::invalid_argument);  // after a good one
  GaussianMapT<float> smaller = map;
  smaller.resize(1);
  smaller.means.setZero();
  smaller.log_scales.setZero();
  smaller.opacity_logits.setZero();
  smaller.colors.setZero();
  smaller.target_logits.setZero();
  EXPECT_THROW(renderer.backward(smaller, img, grad), std::invalid_argument);  // not the rendered map
  RenderImagesT<float> wrong_size;
  wrong_size.resize_zero(5, 5);
  EXPECT_THROW(renderer.backward(map, wrong_size, grad), std::invalid_argument);
}

// Finiteness is checked inside the projection's tasks: a non-finite value in any member of any
// Gaussian (the last of many tasks too) is refused with the reason, and backward() refuses to run
// on what that render left.
TEST(ForwardRender, ANonFiniteParameterAnywhereIsRefusedWithItsReason) {
  SplatRendererT<float> renderer(RenderSettings{2});
  const int n = 5000;  // three projection tasks
  GaussianMapT<float> good;
  good.resize(n);
  for (int i = 0; i < n; ++i) good.means.row(i) << 0.001f * (i % 100), 0.001f * (i / 100), 1.0f;
  good.log_scales.setConstant(std::log(0.005f));
  good.opacity_logits.setZero();
  good.colors.setZero();
  good.target_logits.setZero();
  RenderImagesT<float> img;
  GaussianGradientT<float> grad;
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()};
  for (float bad : bad_values)
    for (int member = 0; member < 5; ++member)
      for (int row : {0, n - 1}) {
        GaussianMapT<float> map = good;
        switch (member) {
          case 0: map.means(row, 2) = bad; break;
          case 1: map.log_scales[row] = bad; break;
          case 2: map.opacity_logits[row] = bad; break;
          case 3: map.colors(row, 1) = bad; break;
          default: map.target_logits[row] = bad; break;
        }
        try {
          renderer.render(map, centred_camera(), geometry::Pose::Identity(), img);
          ADD_FAILURE() << "member " << member << " row " << row << ": no throw";
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("non-finite parameter"), std::string::npos) << e.what();
        }
        EXPECT_THROW(renderer.backward(map, img, grad), std::invalid_argument);
      }
  renderer.render(good, centred_camera(), geometry::Pose::Identity(), img);  // and a good map still renders
  EXPECT_GT(renderer.last_blend_count(), 0);
}

}  // namespace
}  // namespace agdds::splat
