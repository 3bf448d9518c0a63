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

struct Result {
  RenderImages img;
  GaussianGradient grad;
  FisherDiagonal fisher;
  std::string path;
};

Result run(SimdLanes lanes, const GaussianMap& map, const test::TestView& view, const RenderImages& w) {
  SplatRenderer r(RenderSettings{2, lanes});
  Result out;
  out.path = r.lane_path();
  r.render(map, view.camera, view.world_T_camera, out.img);
  r.backward(map, w, out.grad);
  r.fisher_means(map, view.camera, view.world_T_camera, FisherSettings{0.3}, out.fisher);
  return out;
}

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
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  RenderImages w;
  w.resize_zero(71, 45);
  for (auto* ch : {&w.rgb, &w.depth_m, &w.alpha, &w.target})
    for (float& x : *ch) x = u(rng);

  const Result base = run(SimdLanes::kBaseline, map, view, w);
  const Result best = run(SimdLanes::kBest, map, view, w);
  EXPECT_EQ(base.path, "baseline");
  if (best.path != "avx2") GTEST_SKIP() << "this CPU (or build) has no AVX2: only the baseline lanes run here";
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
