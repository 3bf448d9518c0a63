// SSIM and the reference training loss: known values, and every term's hand-written gradient
// against central finite differences of the double-precision evaluation.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "agdds/mapping/ssim.hpp"
#include "agdds/mapping/training_loss.hpp"

namespace agdds::mapping {
namespace {

camera::PinholeCamera small_camera(int w, int h) {
  camera::PinholeCamera c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = 20.0;
  c.cx = w / 2.0;
  c.cy = h / 2.0;
  return c;
}

// Observed frame with random rgb in [0.1, 0.9], depth in [0.5, 1.5] (every 7th pixel invalid),
// mask 0/1.
TrainingFrame random_frame(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.1f, 0.9f), d(0.5f, 1.5f);
  TrainingFrame f = TrainingFrame::blank(small_camera(w, h), geometry::Pose::Identity());
  for (float& v : f.rgb) v = u(rng);
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
    f.depth_m[i] = i % 7 == 3 ? (i % 2 ? 0.0f : std::nanf("")) : d(rng);
    f.target_mask[i] = u(rng) > 0.5f ? 1.0f : 0.0f;
  }
  return f;
}

// Rendered images near the observation, with every difference at least 0.05 away from the L1 kink.
splat::RenderImagesT<double> random_render(const TrainingFrame& obs, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> mag(0.05, 0.3), p(0.05, 0.95);
  std::bernoulli_distribution sgn(0.5);
  splat::RenderImagesT<double> r;
  r.resize_zero(obs.camera.width, obs.camera.height);
  for (std::size_t i = 0; i < r.rgb.size(); ++i) r.rgb[i] = obs.rgb[i] + (sgn(rng) ? 1 : -1) * mag(rng);
  for (std::size_t i = 0; i < r.depth_m.size(); ++i) {
    const double base = is_valid_depth(obs.depth_m[i]) ? obs.depth_m[i] : 1.0;
    r.depth_m[i] = base + (sgn(rng) ? 1 : -1) * mag(rng);
    r.target[i] = p(rng);
  }
  return r;
}

TEST(Ssim, WindowIsNormalisedGaussian) {
  Ssim ssim;
  const auto& g = ssim.window();
  ASSERT_EQ(g.size(), 11u);
  double sum = 0;
  for (double v : g) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(g[k], g[10 - k]);
  EXPECT_NEAR(g[6] / g[5], std::exp(-0.5 / (1.5 * 1.5)), 1e-14);
}

TEST(Ssim, IdenticalImagesGiveOneAndZeroGradient) {
  const TrainingFrame f = random_frame(23, 17, 1);
  Ssim ssim;
  std::vector<float> g(f.rgb.size());  // the float (training) path
  EXPECT_NEAR(ssim.compute(f.rgb.data(), f.rgb.data(), 23, 17, 3, g.data()), 1.0, 1e-12);
  for (float v : g) EXPECT_NEAR(v, 0.0f, 1e-7f);  // a maximum
  std::vector<double> xd(f.rgb.begin(), f.rgb.end()), gd(f.rgb.size());
  EXPECT_NEAR(ssim.compute(xd.data(), f.rgb.data(), 23, 17, 3, gd.data()), 1.0, 1e-12);
  for (double v : gd) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(Ssim, DifferentImagesGiveLessThanOne) {
  const TrainingFrame a = random_frame(16, 16, 2), b = random_frame(16, 16, 3);
  Ssim ssim;
  const double s = ssim.compute(a.rgb.data(), b.rgb.data(), 16, 16, 3, nullptr);
  EXPECT_LT(s, 0.5);
  EXPECT_GT(s, -1.0);
}

TEST(Ssim, GradientMatchesFiniteDifferences) {
  const int w = 14, h = 12, ch = 3;  // window wider than half the image: border terms everywhere
  const TrainingFrame obs = random_frame(w, h, 4);
  std::vector<double> x(obs.rgb.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double& v : x) v = u(rng);
  Ssim ssim;
  std::vector<double> g(x.size());
  ssim.compute(x.data(), obs.rgb.data(), w, h, ch, g.data());
  const double eps = 1e-6;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double x0 = x[i];
    x[i] = x0 + eps;
    const double plus = ssim.compute(x.data(), obs.rgb.data(), w, h, ch, nullptr);
    x[i] = x0 - eps;
    const double minus = ssim.compute(x.data(), obs.rgb.data(), w, h, ch, nullptr);
    x[i] = x0;
    const double fd = (plus - minus) / (2 * eps);
    ASSERT_NEAR(g[i], fd, 1e-8 * (1 + std::abs(fd))) << "value " << i;
  }
}

// The observed image's local means are kept between calls; a kept entry must never outlive the
// values it was made from (same buffer refilled), and every result equals a fresh Ssim's bit for bit.
TEST(Ssim, KeptObservedMeansGiveTheSameBitsAndFollowARefilledImage) {
  const int w = 21, h = 15;
  const TrainingFrame x = random_frame(w, h, 7);
  std::vector<TrainingFrame> views;
  for (int v = 0; v < 10; ++v) views.push_back(random_frame(w, h, 100 + v));  // more than are kept
  const auto fresh = [&](const std::vector<float>& y, std::vector<float>* grad) {
    Ssim s;
    return s.compute(x.rgb.data(), y.data(), w, h, 3, grad->data());
  };
  Ssim kept;
  std::vector<float> g(x.rgb.size()), g_fresh(x.rgb.size());
  for (int round = 0; round < 2; ++round)
    for (const TrainingFrame& v : views) {
      const double s = kept.compute(x.rgb.data(), v.rgb.data(), w, h, 3, g.data());
      EXPECT_EQ(s, fresh(v.rgb, &g_fresh));
      EXPECT_EQ(g, g_fresh);
    }
  EXPECT_EQ(kept.observed_cache_hits(), 0u);  // 10 views cycled through 8 entries: each one evicted before reuse
  const std::vector<float>& y = views[9].rgb;
  kept.compute(x.rgb.data(), y.data(), w, h, 3, g.data());
  EXPECT_EQ(kept.observed_cache_hits(), 1u);

  std::vector<float> buffer = views[0].rgb;  // one buffer, refilled like a camera frame
  const double first = kept.compute(x.rgb.data(), buffer.data(), w, h, 3, g.data());
  EXPECT_EQ(first, fresh(views[0].rgb, &g_fresh));
  buffer[5] += 0.25f;  // one value changed
  const double second = kept.compute(x.rgb.data(), buffer.data(), w, h, 3, g.data());
  EXPECT_EQ(second, fresh(buffer, &g_fresh));
  EXPECT_EQ(g, g_fresh);
  EXPECT_NE(first, second);
  EXPECT_EQ(kept.observed_cache_hits(), 1u);
}

TEST(Ssim, InvalidArgumentsThrow) {
  EXPECT_THROW(Ssim(SsimSettings{10}), std::invalid_argument);
  EXPECT_THROW(Ssim(SsimSettings{11, 0.0}), std::invalid_argument);
  Ssim ssim;
  float v = 0;
  EXPECT_THROW(ssim.compute(&v, &v, 0, 1, 1, nullptr), std::invalid_argument);
  EXPECT_THROW(ssim.compute<float>(nullptr, &v, 1, 1, 1, nullptr), std::invalid_argument);
}

TEST(TrainingLoss, KnownValuesOfConstantOffsets) {
  const int w = 10, h = 8;
  const TrainingFrame obs = random_frame(w, h, 6);
  splat::RenderImagesT<double> r;
  r.resize_zero(w, h);
  int valid = 0;
  for (std::size_t i = 0; i < r.rgb.size(); ++i) r.rgb[i] = obs.rgb[i] + (i % 2 ? 0.1 : -0.1);
  for (std::size_t i = 0; i < r.depth_m.size(); ++i) {
    const bool ok = is_valid_depth(obs.depth_m[i]);
    valid += ok;
    r.depth_m[i] = ok ? obs.depth_m[i] - 0.05 : 100.0;  // invalid pixels must not count
    r.target[i] = 0.5;
  }
  TrainingLoss loss;
  splat::RenderImagesT<double> dL;
  const LossTerms t = loss.evaluate(r, obs, dL);
  EXPECT_NEAR(t.rgb_l1, 0.1, 1e-7);
  EXPECT_NEAR(t.depth_l1_m, 0.05, 1e-7);
  EXPECT_EQ(t.valid_depth_pixels, valid);
  EXPECT_NEAR(t.target_bce, std::log(2.0), 1e-12);
  EXPECT_LT(t.ssim, 1.0);
  EXPECT_NEAR(t.total, 0.8 * 0.1 + 0.2 * (1 - t.ssim) + 0.05 + 0.1 * std::log(2.0), 1e-7);
  // Shapes as SplatRenderer::backward takes them; alpha empty (zero gradient).
  EXPECT_EQ(dL.width, w);
  EXPECT_EQ(dL.height, h);
  EXPECT_EQ(dL.rgb.size(), r.rgb.size());
  EXPECT_EQ(dL.depth_m.size(), r.depth_m.size());
  EXPECT_EQ(dL.target.size(), r.target.size());
  EXPECT_TRUE(dL.alpha.empty());
  for (std::size_t i = 0; i < r.depth_m.size(); ++i) {
    if (is_valid_depth(obs.depth_m[i])) EXPECT_DOUBLE_EQ(dL.depth_m[i], -1.0 / valid);
    else EXPECT_EQ(dL.depth_m[i], 0.0);
  }
}

TEST(TrainingLoss, IdenticalImagesGiveOnlyTheBceFloor) {
  const TrainingFrame obs = random_frame(12, 12, 7);
  splat::RenderImagesT<double> r;
  r.resize_zero(12, 12);
  for (std::size_t i = 0; i < r.rgb.size(); ++i) r.rgb[i] = obs.rgb[i];
  for (std::size_t i = 0; i < r.depth_m.size(); ++i) {
    r.depth_m[i] = is_valid_depth(obs.depth_m[i]) ? obs.depth_m[i] : 0.0;
    r.target[i] = obs.target_mask[i];  // 0/1 exactly: clamped to 1e-6 from the ends
  }
  TrainingLoss loss;
  splat::RenderImagesT<double> dL;
  const LossTerms t = loss.evaluate(r, obs, dL);
  EXPECT_NEAR(t.ssim, 1.0, 1e-12);
  EXPECT_EQ(t.rgb_l1, 0.0);
  EXPECT_EQ(t.depth_l1_m, 0.0);
  EXPECT_NEAR(t.target_bce, -std::log(1 - 1e-6), 1e-9);
  for (double g : dL.target) EXPECT_EQ(g, 0.0);  // clamp active
}

struct TermCase {
  const char* name;
  LossWeights weights;
};

class LossGradient : public ::testing::TestWithParam<TermCase> {};

TEST_P(LossGradient, MatchesFiniteDifferences) {
  const int w = 13, h = 11;
  for (unsigned seed : {11u, 12u}) {
    const TrainingFrame obs = random_frame(w, h, seed);
    splat::RenderImagesT<double> r = random_render(obs, seed + 100);
    TrainingLoss loss(GetParam().weights);
    splat::RenderImagesT<double> dL, scratch;
    loss.evaluate(r, obs, dL);
    const double eps = 1e-6;
    auto check = [&](std::vector<double>& channel, const std::vector<double>& grad, const char* what) {
      for (std::size_t i = 0; i < channel.size(); ++i) {
        const double v0 = channel[i];
        channel[i] = v0 + eps;
        const double plus = loss.evaluate(r, obs, scratch).total;
        channel[i] = v0 - eps;
        const double minus = loss.evaluate(r, obs, scratch).total;
        channel[i] = v0;
        const double fd = (plus - minus) / (2 * eps);
        ASSERT_NEAR(grad[i], fd, 1e-7 * (1 + std::abs(fd))) << what << " " << i << " seed " << seed;
      }
    };
    check(r.rgb, dL.rgb, "rgb");
    check(r.depth_m, dL.depth_m, "depth");
    check(r.target, dL.target, "target");
  }
}

INSTANTIATE_TEST_SUITE_P(Terms, LossGradient,
                         ::testing::Values(TermCase{"RgbL1", {0.8, 0, 0, 0}}, TermCase{"Dssim", {0, 0.2, 0, 0}},
                                           TermCase{"DepthL1", {0, 0, 1.0, 0}}, TermCase{"TargetBce", {0, 0, 0, 0.1}},
                                           TermCase{"Reference", LossWeights{}}),
                         [](const ::testing::TestParamInfo<TermCase>& i) { return std::string(i.param.name); });

TEST(TrainingLoss, FloatAgreesWithDouble) {
  const TrainingFrame obs = random_frame(16, 16, 21);
  const splat::RenderImagesT<double> rd = random_render(obs, 22);
  splat::RenderImagesT<float> rf;
  rf.resize_zero(16, 16);
  for (std::size_t i = 0; i < rd.rgb.size(); ++i) rf.rgb[i] = static_cast<float>(rd.rgb[i]);
  for (std::size_t i = 0; i < rd.depth_m.size(); ++i) {
    rf.depth_m[i] = static_cast<float>(rd.depth_m[i]);
    rf.target[i] = static_cast<float>(rd.target[i]);
  }
  TrainingLoss loss;
  splat::RenderImagesT<double> dd;
  splat::RenderImagesT<float> df;
  const double ld = loss.evaluate(rd, obs, dd).total, lf = loss.evaluate(rf, obs, df).total;
  EXPECT_NEAR(ld, lf, 1e-6);
  for (std::size_t i = 0; i < dd.rgb.size(); ++i) EXPECT_NEAR(dd.rgb[i], df.rgb[i], 1e-6 * (1 + std::abs(dd.rgb[i])));
}

TEST(TrainingLoss, AnyThreadCountGivesTheSameBits) {
  const TrainingFrame obs = random_frame(37, 29, 41);
  const splat::RenderImagesT<double> rd = random_render(obs, 42);
  splat::RenderImagesT<float> rf;
  rf.resize_zero(37, 29);
  for (std::size_t i = 0; i < rd.rgb.size(); ++i) rf.rgb[i] = static_cast<float>(rd.rgb[i]);
  for (std::size_t i = 0; i < rd.depth_m.size(); ++i) {
    rf.depth_m[i] = static_cast<float>(rd.depth_m[i]);
    rf.target[i] = static_cast<float>(rd.target[i]);
  }
  TrainingLoss one(LossWeights{}, SsimSettings{}, 1);
  splat::RenderImagesT<float> d1;
  const double l1 = one.evaluate(rf, obs, d1).total;
  for (int threads : {2, 3}) {
    TrainingLoss many(LossWeights{}, SsimSettings{}, threads);
    splat::RenderImagesT<float> dn;
    for (int repeat = 0; repeat < 2; ++repeat) {  // a reused workspace carries nothing over
      EXPECT_EQ(many.evaluate(rf, obs, dn).total, l1) << threads;
      EXPECT_EQ(dn.rgb, d1.rgb) << threads;
      EXPECT_EQ(dn.depth_m, d1.depth_m);
      EXPECT_EQ(dn.target, d1.target);
    }
  }
  EXPECT_THROW(TrainingLoss(LossWeights{}, SsimSettings{}, 0), std::invalid_argument);
}

TEST(TrainingLoss, InvalidInputThrows) {
  const TrainingFrame obs = random_frame(8, 8, 31);
  TrainingLoss loss;
  splat::RenderImagesT<float> r, dL;
  r.resize_zero(8, 7);
  EXPECT_THROW(loss.evaluate(r, obs, dL), std::invalid_argument);  // wrong size
  r.resize_zero(8, 8);
  r.target.clear();
  EXPECT_THROW(loss.evaluate(r, obs, dL), std::invalid_argument);  // missing channel
  r.resize_zero(8, 8);
  r.rgb[5] = std::nanf("");
  EXPECT_THROW(loss.evaluate(r, obs, dL), std::invalid_argument);  // non-finite render
  r.resize_zero(8, 8);
  TrainingFrame bad = obs;
  bad.rgb[0] = 1.5f;
  EXPECT_THROW(loss.evaluate(r, bad, dL), std::invalid_argument);  // observation out of range
  bad = obs;
  bad.depth_m.pop_back();
  EXPECT_THROW(loss.evaluate(r, bad, dL), std::invalid_argument);
  EXPECT_THROW(TrainingLoss(LossWeights{-1, 0, 0, 0}), std::invalid_argument);
  EXPECT_NO_THROW(loss.evaluate(r, obs, dL));
}

}  // namespace
}  // namespace agdds::mapping
