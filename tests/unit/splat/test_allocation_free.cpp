// After the first step at a given size, a training step (render + backward) and a Fisher call
// allocate nothing: counted by the operator new replacement of tests/support (AllocationCounter).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "agdds/splat/splat_renderer.hpp"
#include "agdds/testing/allocation_counter.hpp"
#include "splat_test_scenes.hpp"


namespace agdds::splat {
namespace {

TEST(AllocationFree, RepeatedStepsAndFisherCallsDoNotAllocate) {
  const test::TestView view = test::make_view(64, 48);
  const GaussianMap map = test::random_cluster<float>(400, 13, 0.12, 0.004, 0.03);
  SplatRenderer renderer(RenderSettings{2});
  RenderImages img, dL;
  dL.resize_zero(64, 48);
  std::fill(dL.depth_m.begin(), dL.depth_m.end(), 1.0f);
  std::fill(dL.rgb.begin(), dL.rgb.end(), 0.5f);
  GaussianGradient grad;
  FisherDiagonal fisher;
  // Warm-up sizes every buffer.
  renderer.render(map, view.camera, view.world_T_camera, img);
  renderer.backward(map, dL, grad);
  renderer.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{0.5}, fisher);

  // The counter sees allocations (a direct call is never elided, unlike a new-expression).
  {
    agdds::testing::AllocationCounter probe;
    ::operator delete(::operator new(16));
    ASSERT_EQ(probe.count(), 1);
  }

  long allocations = 0;
  {
    agdds::testing::AllocationCounter counter;
    for (int step = 0; step < 5; ++step) {
      renderer.render(map, view.camera, view.world_T_camera, img);
      renderer.backward(map, dL, grad);
      renderer.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{0.5}, fisher);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(renderer.last_blend_count(), 0);
}

}  // namespace
}  // namespace agdds::splat
