// Adam per parameter group: the first two steps equal a hand computation of the PyTorch update,
// the means' learning rate decays log-linearly, a quadratic is minimised, and the state follows
// pruning/densification.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "agdds/mapping/adam.hpp"

namespace agdds::mapping {
namespace {

splat::GaussianMap filled_map(int n, float value) {
  splat::GaussianMap m;
  m.resize(n);
  m.means.setConstant(value);
  m.log_scales.setConstant(value);
  m.opacity_logits.setConstant(value);
  m.colors.setConstant(value);
  m.target_logits.setConstant(value);
  return m;
}

TEST(Adam, MeansLearningRateDecaysLogLinearly) {
  AdamSettings s;
  s.scene_extent_m = 2.0;
  s.means_decay_steps = 1000;
  EXPECT_NEAR(means_learning_rate(s, 0), 3.2e-4, 1e-15);
  EXPECT_NEAR(means_learning_rate(s, 1000), 3.2e-6, 1e-17);
  EXPECT_NEAR(means_learning_rate(s, 500), std::sqrt(3.2e-4 * 3.2e-6), 1e-15);  // geometric mean
  EXPECT_NEAR(means_learning_rate(s, 5000), 3.2e-6, 1e-17);                      // stays at the end
  EXPECT_NEAR(means_learning_rate(s, -3), 3.2e-4, 1e-15);
}

TEST(Adam, FirstTwoStepsMatchHandComputation) {
  AdamSettings s;  // reference learning rates, extent 1
  GaussianAdam adam(s, 2);
  splat::GaussianMap map = filled_map(2, 1.0f);
  splat::GaussianGradient g1 = filled_map(2, 0.0f), g2 = filled_map(2, 0.0f);
  g1.means << 0.3f, -2.0f, 1e-3f, 4.0f, 0.5f, -0.25f;
  g1.log_scales << 0.7f, -0.1f;
  g1.opacity_logits << -1.5f, 2.0f;
  g1.colors << 0.2f, 0.2f, -0.2f, 1.0f, -1.0f, 3.0f;
  g1.target_logits << 0.05f, -8.0f;
  g2.means << -0.1f, -1.0f, 2e-3f, 1.0f, 0.5f, 0.25f;
  g2.log_scales << 0.1f, 0.2f;
  g2.opacity_logits << 1.5f, 1.0f;
  g2.colors << -0.2f, 0.4f, -0.2f, 0.5f, -1.5f, 2.0f;
  g2.target_logits << 0.0f, -4.0f;

  const double b1 = 0.9, b2 = 0.999, eps = 1e-15;
  // Step 1: m = (1-b1) g, v = (1-b2) g^2, bias corrections 1-b1 and 1-b2: update = lr g / (|g| + eps).
  // Step 2: m = b1 (1-b1) g1 + (1-b1) g2, v = b2 (1-b2) g1^2 + (1-b2) g2^2, corrections 1-b1^2, 1-b2^2.
  auto expected = [&](double p0, double a, double b, double lr1, double lr2, bool two) {
    double p = p0 - lr1 * a / (std::abs(a) + eps);
    if (!two) return p;
    const double m = b1 * (1 - b1) * a + (1 - b1) * b;
    const double v = b2 * (1 - b2) * a * a + (1 - b2) * b * b;
    return p - (lr2 / (1 - b1 * b1)) * m / (std::sqrt(v) / std::sqrt(1 - b2 * b2) + eps);
  };
  const double lr_m1 = means_learning_rate(s, 0), lr_m2 = means_learning_rate(s, 1);
  EXPECT_DOUBLE_EQ(adam.next_means_learning_rate(), 1.6e-4);
  for (int step = 1; step <= 2; ++step) {
    adam.step(map, step == 1 ? g1 : g2);
    EXPECT_EQ(adam.step_count(), step);
    const bool two = step == 2;
    for (int i = 0; i < 2; ++i) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(map.means(i, k), expected(1.0, g1.means(i, k), g2.means(i, k), lr_m1, lr_m2, two), 3e-7);
        EXPECT_NEAR(map.colors(i, k), expected(1.0, g1.colors(i, k), g2.colors(i, k), 2.5e-3, 2.5e-3, two), 3e-7);
      }
      EXPECT_NEAR(map.log_scales[i], expected(1.0, g1.log_scales[i], g2.log_scales[i], 5e-3, 5e-3, two), 3e-7);
      EXPECT_NEAR(map.opacity_logits[i],
                  expected(1.0, g1.opacity_logits[i], g2.opacity_logits[i], 5e-2, 5e-2, two), 3e-7);
      EXPECT_NEAR(map.target_logits[i],
                  expected(1.0, g1.target_logits[i], g2.target_logits[i], 2.5e-3, 2.5e-3, two), 3e-7);
    }
  }
  // A zero gradient on the first step leaves the parameter where it is (0 / (0 + eps)).
  GaussianAdam fresh(s, 2);
  splat::GaussianMap still = filled_map(2, 1.0f);
  fresh.step(still, filled_map(2, 0.0f));
  EXPECT_EQ(still.means(0, 0), 1.0f);
}

TEST(Adam, MinimisesAQuadratic) {
  // L = sum_k w_k (p_k - q_k)^2 over every parameter, with different curvatures per entry.
  AdamSettings s;
  s.means_lr_per_extent = 2e-2;
  s.means_final_fraction = 0.01;
  s.means_decay_steps = 2000;
  s.log_scales_lr = s.opacity_logits_lr = s.colors_lr = s.target_logits_lr = 1e-2;
  const int n = 4;
  splat::GaussianMap map = filled_map(n, 0.0f), target = filled_map(n, 0.0f);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      target.means(i, k) = 0.3f * (i - 1.5f) + 0.1f * k;
      target.colors(i, k) = -0.5f + 0.2f * i - 0.1f * k;
    }
    target.log_scales[i] = -4.0f + 0.1f * i;
    target.opacity_logits[i] = 2.0f - i;
    target.target_logits[i] = -1.0f + 0.5f * i;
  }
  map.log_scales.setConstant(-3.0f);
  GaussianAdam adam(s, n);
  auto loss_and_grad = [&](splat::GaussianGradient& g) {
    double L = 0;
    auto term = [&](float p, float q, float w, float& out) {
      L += w * (p - q) * (p - q);
      out = 2 * w * (p - q);
    };
    g = filled_map(n, 0.0f);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        term(map.means(i, k), target.means(i, k), 1.0f + k, g.means(i, k));
        term(map.colors(i, k), target.colors(i, k), 0.1f + i, g.colors(i, k));
      }
      term(map.log_scales[i], target.log_scales[i], 3.0f, g.log_scales[i]);
      term(map.opacity_logits[i], target.opacity_logits[i], 0.5f, g.opacity_logits[i]);
      term(map.target_logits[i], target.target_logits[i], 10.0f, g.target_logits[i]);
    }
    return L;
  };
  splat::GaussianGradient g;
  const double initial = loss_and_grad(g);
  double L = initial;
  for (int step = 0; step < 3000; ++step) {
    adam.step(map, g);
    L = loss_and_grad(g);
  }
  EXPECT_LT(L, 1e-4 * initial) << "initial " << initial << " final " << L;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(map.means(i, k), target.means(i, k), 5e-3);
    EXPECT_NEAR(map.target_logits[i], target.target_logits[i], 5e-3);
  }
}

TEST(Adam, RemapRowsKeepsMovedStateAndZeroesNewRows) {
  GaussianAdam adam(AdamSettings{}, 3);
  splat::GaussianMap map = filled_map(3, 0.0f);
  splat::GaussianGradient g = filled_map(3, 0.0f);
  for (int i = 0; i < 3; ++i) g.log_scales[i] = static_cast<float>(i + 1);
  adam.step(map, g);
  const std::vector<float> before = adam.log_scales_moments().m;  // 0.1, 0.2, 0.3
  adam.remap_rows({2, -1, 0, 2});                                 // prune row 1, duplicate 2, add one
  EXPECT_EQ(adam.size(), 4);
  EXPECT_EQ(adam.step_count(), 1);
  const auto& m = adam.log_scales_moments().m;
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0], before[2]);
  EXPECT_EQ(m[1], 0.0f);
  EXPECT_EQ(m[2], before[0]);
  EXPECT_EQ(m[3], before[2]);
  EXPECT_EQ(adam.means_moments().m.size(), 12u);
  EXPECT_THROW(adam.step(map, g), std::invalid_argument);  // map not resized yet
  splat::GaussianMap map4 = filled_map(4, 0.0f);
  EXPECT_NO_THROW(adam.step(map4, filled_map(4, 0.0f)));
  EXPECT_THROW(adam.remap_rows({4}), std::invalid_argument);
  EXPECT_THROW(adam.remap_rows({-2}), std::invalid_argument);
}

TEST(Adam, InvalidInputThrowsAndChangesNothing) {
  AdamSettings bad;
  bad.eps = 0;
  EXPECT_THROW(GaussianAdam(bad, 1), std::invalid_argument);
  bad = AdamSettings{};
  bad.beta2 = 1.0;
  EXPECT_THROW(GaussianAdam(bad, 1), std::invalid_argument);
  bad = AdamSettings{};
  bad.colors_lr = std::nan("");
  EXPECT_THROW(GaussianAdam(bad, 1), std::invalid_argument);
  EXPECT_THROW(GaussianAdam(AdamSettings{}, -1), std::invalid_argument);

  GaussianAdam adam(AdamSettings{}, 2);
  splat::GaussianMap map = filled_map(2, 1.0f);
  splat::GaussianGradient g = filled_map(2, 0.5f);
  g.colors(1, 2) = std::nanf("");
  EXPECT_THROW(adam.step(map, g), std::invalid_argument);
  EXPECT_THROW(adam.step(map, filled_map(3, 0.5f)), std::invalid_argument);
  EXPECT_EQ(adam.step_count(), 0);
  EXPECT_EQ(map.means(0, 0), 1.0f);
}

}  // namespace
}  // namespace agdds::mapping

namespace agdds::mapping {
namespace {

TEST(Adam, ThreadCountDoesNotChangeTheResult) {
  // 1001 Gaussians: the slices of 3 threads do not divide the groups evenly.
  auto run = [](int threads) {
    splat::GaussianMap map = filled_map(1001, 0.5f);
    GaussianAdam adam(AdamSettings{}, map.size(), threads);
    for (int step = 0; step < 3; ++step) {
      splat::GaussianGradient g = filled_map(1001, 0.0f);
      for (int i = 0; i < g.size(); ++i) {
        const float x = 1e-3f * static_cast<float>((i * 37 + step * 11) % 101 - 50);
        g.means.row(i) << x, -x, 2 * x;
        g.log_scales[i] = x;
        g.opacity_logits[i] = -x;
        g.colors.row(i) << x, x, -x;
        g.target_logits[i] = 3 * x;
      }
      adam.step(map, g);
    }
    return map;
  };
  const splat::GaussianMap a = run(1), b = run(2), c = run(3);
  EXPECT_EQ(a.means, b.means);
  EXPECT_EQ(a.means, c.means);
  EXPECT_EQ(a.colors, c.colors);
  EXPECT_EQ(a.target_logits, b.target_logits);
  EXPECT_NE(a.means, filled_map(1001, 0.5f).means);  // it did move
  EXPECT_THROW(GaussianAdam(AdamSettings{}, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::mapping
