// After the first training step at a given image size, the loss and the Adam step allocate
// nothing: counted per stage by replacing the global operator new for this test binary. (The
// renderer's own buffers can still grow while the map changes, when more splat-tile pairs appear
// than at warm-up; that is amortised growth of its capacity and is counted here but not asserted.)

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "agdds/mapping/adam.hpp"
#include "agdds/mapping/training_loss.hpp"
#include "agdds/splat/splat_renderer.hpp"
#include "agdds/testing/allocation_counter.hpp"


namespace agdds::mapping {
namespace {

TEST(AllocationFree, LossAndAdamInRepeatedTrainingStepsDoNotAllocate) {
  camera::PinholeCamera cam;
  cam.width = 48;
  cam.height = 40;
  cam.fx = cam.fy = 50.0;
  cam.cx = 24.0;
  cam.cy = 20.0;
  TrainingFrame frame = TrainingFrame::blank(cam, geometry::Pose::Identity());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& v : frame.rgb) v = u(rng);
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i) {
    frame.depth_m[i] = i % 5 ? 1.0f + 0.2f * u(rng) : 0.0f;
    frame.target_mask[i] = u(rng) > 0.5f ? 1.0f : 0.0f;
  }
  splat::GaussianMap map;
  map.resize(300);
  for (int i = 0; i < map.size(); ++i) {
    map.means.row(i) << 0.6f * (u(rng) - 0.5f), 0.5f * (u(rng) - 0.5f), 1.0f + 0.3f * u(rng);
    map.log_scales[i] = std::log(0.01f + 0.02f * u(rng));
    map.opacity_logits[i] = 2.0f * u(rng) - 0.5f;
    map.colors.row(i) << u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f;
    map.target_logits[i] = 2.0f * u(rng) - 1.0f;
  }
  splat::SplatRenderer renderer(splat::RenderSettings{2});
  TrainingLoss loss(LossWeights{}, SsimSettings{}, 2);
  GaussianAdam adam(AdamSettings{}, map.size());
  splat::RenderImages img, dL;
  splat::GaussianGradient grad;
  long by_stage[4] = {0, 0, 0, 0};
  const agdds::testing::AllocationCounter* counter = nullptr;  // null while warming up
  auto allocations = [&] { return counter ? counter->count() : 0L; };
  auto step = [&] {
    long before = allocations();
    renderer.render(map, frame.camera, frame.world_T_camera, img);
    by_stage[0] += allocations() - before;
    before = allocations();
    const double total = loss.evaluate(img, frame, dL).total;
    by_stage[1] += allocations() - before;
    before = allocations();
    renderer.backward(map, dL, grad);
    by_stage[2] += allocations() - before;
    before = allocations();
    adam.step(map, grad);
    by_stage[3] += allocations() - before;
    return total;
  };
  step();  // warm-up sizes every buffer

  // The counter sees allocations (a direct call is never elided, unlike a new-expression).
  {
    agdds::testing::AllocationCounter probe;
    ::operator delete(::operator new(16));
    ASSERT_EQ(probe.count(), 1);
  }

  double total = 0;
  {
    agdds::testing::AllocationCounter counting;
    counter = &counting;
    for (int s = 0; s < 5; ++s) total += step();
    counter = nullptr;
  }
  EXPECT_EQ(by_stage[1], 0) << "loss";
  EXPECT_EQ(by_stage[3], 0) << "adam";
  RecordProperty("renderer_allocations", static_cast<int>(by_stage[0] + by_stage[2]));
  EXPECT_GT(total, 0.0);
  EXPECT_GT(renderer.last_blend_count(), 0);
}

}  // namespace
}  // namespace agdds::mapping
