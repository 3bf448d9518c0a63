// The thread count changes speed only: images, gradients and Fisher diagonals are bitwise equal
// for 1, 2 and 3 threads (tiles own their pixels and slots; reductions run in a fixed order).

#include <gtest/gtest.h>

#include <random>

#include "agdds/splat/splat_renderer.hpp"
#include "splat_test_scenes.hpp"

namespace agdds::splat {
namespace {

TEST(ThreadCount, MultithreadedResultEqualsSingleThreaded) {
  // Non-multiple-of-16 size so edge tiles are partial; enough Gaussians that tiles hold many.
  const test::TestView view = test::make_view(70, 45);
  const GaussianMap map = test::random_cluster<float>(800, 21, 0.15, 0.004, 0.03);
  const RenderImages w = test::random_weights(70, 45, 3);

  const test::FullPass one = test::full_pass(RenderSettings{1}, map, view, w);
  ASSERT_GT(*std::max_element(one.img.alpha.begin(), one.img.alpha.end()), 0.5f);
  for (int threads : {2, 3}) {
    const test::FullPass many = test::full_pass(RenderSettings{threads}, map, view, w);
    EXPECT_EQ(many.img.rgb, one.img.rgb) << threads;
    EXPECT_EQ(many.img.depth_m, one.img.depth_m) << threads;
    EXPECT_EQ(many.img.alpha, one.img.alpha) << threads;
    EXPECT_EQ(many.img.target, one.img.target) << threads;
    EXPECT_TRUE(many.grad.means == one.grad.means) << threads;
    EXPECT_TRUE(many.grad.log_scales == one.grad.log_scales) << threads;
    EXPECT_TRUE(many.grad.opacity_logits == one.grad.opacity_logits) << threads;
    EXPECT_TRUE(many.grad.colors == one.grad.colors) << threads;
    EXPECT_TRUE(many.grad.target_logits == one.grad.target_logits) << threads;
    EXPECT_TRUE(many.fisher.means == one.fisher.means) << threads;
  }
}

TEST(ThreadCount, RepeatedStepsOnOneRendererGiveTheSameResult) {
  // The reused workspace carries nothing over from one call to the next.
  const test::TestView view = test::make_view(48, 40);
  const GaussianMap a = test::random_cluster<float>(300, 5, 0.12, 0.004, 0.03);
  const GaussianMap b = test::random_cluster<float>(120, 6, 0.12, 0.004, 0.03);
  RenderImages w;
  w.resize_zero(48, 40);
  std::fill(w.depth_m.begin(), w.depth_m.end(), 1.0f);
  SplatRenderer r(RenderSettings{2});
  RenderImages img_first, img_again;
  GaussianGradient g_first, g_again;
  r.render(a, view.camera, view.world_T_camera, img_first);
  r.backward(a, w, g_first);
  r.render(b, view.camera, view.world_T_camera, img_again);
  r.backward(b, w, g_again);
  r.render(a, view.camera, view.world_T_camera, img_again);
  r.backward(a, w, g_again);
  EXPECT_EQ(img_again.rgb, img_first.rgb);
  EXPECT_TRUE(g_again.means == g_first.means);
  EXPECT_TRUE(g_again.log_scales == g_first.log_scales);
}

}  // namespace
}  // namespace agdds::splat
