// The AVX2 lane pack (8 lanes over 4 columns x 2 rows) against the baseline SSE2 one (4 lanes of
// a row): the same images bit for bit (every lane does the same arithmetic), gradients and
// Fisher sums equal up to float rounding (their lanes are added in another order).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "agdds/splat/splat_renderer.hpp"
#include "splat_test_scenes.hpp"

namespace agdds::splat {
namespace {

// Largest |a - b| over the largest |b|: 0 when equal.
template <typename M>
double relative_gap(const M& a, const M& b) {
  const double scale = b.cwiseAbs().maxCoeff();
  return scale > 0 ? (a - b).cwiseAbs().maxCoeff() / scale : (a - b).cwiseAbs().maxCoeff();
}

TEST(LanePaths, Avx2MatchesTheBaselineLanes) {
  const char* env = std::getenv("AGDDS_SPLAT_LANES");
  if (env != nullptr && std::string(env) == "baseline") GTEST_SKIP() << "AGDDS_SPLAT_LANES=baseline is set";
  // Odd size: partial edge tiles, and boxes that start and end on odd rows.
  const test::TestView view = test::make_view(71, 45);
  const GaussianMap map = test::random_cluster<float>(900, 8, 0.15, 0.003, 0.03);
  const RenderImages w = test::random_weights(71, 45, 4);

  const test::FullPass base = test::full_pass(RenderSettings{2, SimdLanes::kBaseline}, map, view, w);
  const test::FullPass best = test::full_pass(RenderSettings{2, SimdLanes::kBest}, map, view, w);
  EXPECT_EQ(base.lane_path, "baseline");
  if (best.lane_path != "avx2") GTEST_SKIP() << "this CPU (or build) has no AVX2: only the baseline lanes run here";
  ASSERT_GT(*std::max_element(base.img.alpha.begin(), base.img.alpha.end()), 0.5f);
  EXPECT_EQ(best.img.rgb, base.img.rgb);
  EXPECT_EQ(best.img.depth_m, base.img.depth_m);
  EXPECT_EQ(best.img.alpha, base.img.alpha);
  EXPECT_EQ(best.img.target, base.img.target);
  EXPECT_LT(relative_gap(best.grad.means, base.grad.means), 1e-5);
  EXPECT_LT(relative_gap(best.grad.log_scales, base.grad.log_scales), 1e-5);
  EXPECT_LT(relative_gap(best.grad.opacity_logits, base.grad.opacity_logits), 1e-5);
  EXPECT_LT(relative_gap(best.grad.colors, base.grad.colors), 1e-5);
  EXPECT_LT(relative_gap(best.grad.target_logits, base.grad.target_logits), 1e-5);
  EXPECT_LT(relative_gap(best.fisher.means, base.fisher.means), 1e-5);
  // Not vacuous: there are gradients and Fisher sums to compare.
  EXPECT_GT(base.grad.means.cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT(base.fisher.means.cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace agdds::splat
