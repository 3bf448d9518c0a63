// The Fisher diagonal over means equals its definition, sum over pixels of the squared per-pixel
// gradient of rendered depth (and colour), computed here by brute force with one backward per
// pixel and one-hot dL/dD.

#include <gtest/gtest.h>

#include "agdds/splat/splat_renderer.hpp"
#include "splat_test_scenes.hpp"

namespace agdds::splat {
namespace {

Eigen::MatrixXd brute_force_fisher(const GaussianMapT<double>& map, const test::TestView& view, double color_weight) {
  SplatRendererT<double> r(RenderSettings{1});
  const int w = view.camera.width, h = view.camera.height;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(map.size(), 3);
  RenderImagesT<double> img;
  GaussianGradientT<double> grad;
  r.render(map, view.camera, view.world_T_camera, img);
  for (int q = 0; q < w * h; ++q) {
    RenderImagesT<double> one_hot;
    one_hot.width = w;
    one_hot.height = h;
    one_hot.depth_m.assign(w * h, 0.0);
    one_hot.depth_m[q] = 1.0;
    r.backward(map, one_hot, grad);
    H += grad.means.array().square().matrix();
    if (color_weight > 0)
      for (int c = 0; c < 3; ++c) {
        RenderImagesT<double> one_hot_rgb;
        one_hot_rgb.width = w;
        one_hot_rgb.height = h;
        one_hot_rgb.rgb.assign(3 * w * h, 0.0);
        one_hot_rgb.rgb[3 * q + c] = 1.0;
        r.backward(map, one_hot_rgb, grad);
        H += color_weight * grad.means.array().square().matrix();
      }
  }
  return H;
}

TEST(FisherDiagonal, DepthTermMatchesBruteForceSquaredPerPixelGradients) {
  const test::TestView view = test::make_view(20, 16);
  const GaussianMapT<double> map = test::random_cluster<double>(6, 4);
  SplatRendererT<double> r(RenderSettings{2});
  FisherDiagonal H;
  r.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{}, H);
  const Eigen::MatrixXd expected = brute_force_fisher(map, view, 0.0);
  ASSERT_EQ(H.size(), map.size());
  ASSERT_GT(expected.maxCoeff(), 1e-3);
  EXPECT_LT((H.means - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.maxCoeff())
      << "fisher\n" << H.means << "\nbrute force\n" << expected;
  // Squaring happens per pixel, before summing: the square of the summed gradient is different.
  SplatRendererT<double> r1(RenderSettings{1});
  RenderImagesT<double> img, ones;
  r1.render(map, view.camera, view.world_T_camera, img);
  ones.width = img.width;
  ones.height = img.height;
  ones.depth_m.assign(img.pixel_count(), 1.0);
  GaussianGradientT<double> summed;
  r1.backward(map, ones, summed);
  EXPECT_GT((H.means - summed.means.array().square().matrix()).cwiseAbs().maxCoeff(), 1e-3 * expected.maxCoeff());
}

TEST(FisherDiagonal, ColourTermAddsWeightedSquaredRgbGradients) {
  const test::TestView view = test::make_view(16, 16);
  const GaussianMapT<double> map = test::random_cluster<double>(5, 8);
  SplatRendererT<double> r(RenderSettings{1});
  FisherDiagonal H;
  r.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{0.25}, H);
  const Eigen::MatrixXd expected = brute_force_fisher(map, view, 0.25);
  EXPECT_LT((H.means - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.maxCoeff());
}

TEST(FisherDiagonal, FloatAgreesWithDouble) {
  const test::TestView view = test::make_view(48, 40);
  const GaussianMapT<double> map = test::random_cluster<double>(60, 12, 0.1, 0.005, 0.03);
  SplatRendererT<double> rd(RenderSettings{1});
  SplatRendererT<float> rf(RenderSettings{2});
  FisherDiagonal hd, hf;
  rd.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{}, hd);
  rf.fisher_means(map.cast<float>(), view.camera, view.world_T_camera, FisherSettings{}, hf);
  EXPECT_LT((hf.means - hd.means).cwiseAbs().maxCoeff(), 1e-3 * hd.means.maxCoeff());
}

TEST(FisherDiagonal, EmptyViewHasZeroInformation) {
  const test::TestView view = test::make_view(32, 24);
  // Everything behind the camera.
  GaussianMapT<float> map = test::random_cluster<float>(20, 3);
  for (int i = 0; i < map.size(); ++i)
    map.means.row(i) = (view.world_T_camera * Eigen::Vector3d(0.0, 0.0, -1.0 - 0.01 * i)).cast<float>().transpose();
  SplatRenderer r;
  FisherDiagonal H;
  r.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{1.0}, H);
  ASSERT_EQ(H.size(), 20);
  EXPECT_EQ(H.means.cwiseAbs().maxCoeff(), 0.0);
  // And a map with no Gaussians at all.
  GaussianMapT<float> empty;
  empty.resize(0);
  r.fisher_means(empty, view.camera, view.world_T_camera, FisherSettings{}, H);
  EXPECT_EQ(H.size(), 0);
}

TEST(FisherAccumulator, SumsViewsAndRejectsMismatchedSizes) {
  FisherAccumulator acc(2);
  FisherDiagonal a, b;
  a.set_zero(2);
  b.set_zero(2);
  a.means << 1, 2, 3, 4, 5, 6;
  b.means << 0.5, 0, 0, 0, 0, 1;
  acc.add_view(a);
  acc.add_view(b);
  EXPECT_EQ(acc.view_count(), 2);
  EXPECT_DOUBLE_EQ(acc.total().means(0, 0), 1.5);
  EXPECT_DOUBLE_EQ(acc.total().means(1, 2), 7.0);
  FisherDiagonal c;
  c.set_zero(3);
  EXPECT_THROW(acc.add_view(c), std::invalid_argument);
  acc.reset(3);
  EXPECT_EQ(acc.view_count(), 0);
  EXPECT_EQ(acc.total().size(), 3);
}

}  // namespace
}  // namespace agdds::splat
