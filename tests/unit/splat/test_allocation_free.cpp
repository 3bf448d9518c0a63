// After the first step at a given size, a training step (render + backward) and a Fisher call
// allocate nothing: counted by replacing the global operator new for this test binary.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "agdds/splat/splat_renderer.hpp"
#include "splat_test_scenes.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
  g_allocations = 0;
  g_counting = true;
  ::operator delete(::operator new(16));
  g_counting = false;
  ASSERT_EQ(g_allocations.load(), 1);

  g_allocations = 0;
  g_counting = true;
  for (int step = 0; step < 5; ++step) {
    renderer.render(map, view.camera, view.world_T_camera, img);
    renderer.backward(map, dL, grad);
    renderer.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{0.5}, fisher);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(renderer.last_blend_count(), 0);
}

}  // namespace
}  // namespace agdds::splat
