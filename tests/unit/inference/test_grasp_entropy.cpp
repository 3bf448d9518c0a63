// grad eta = E[grad h] - E[h grad E] + E[h] E[grad E]:
// - exact on a discrete family (every expectation a finite sum) against central differences of eta;
// - through the Langevin sampler on a family with a known eta(w), against finite differences of
//   eta re-sampled with the same seed (common random numbers) and against the exact derivative;
// - on the grasp model: the per-point accumulation is the gradient of the score-function surrogate.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "agdds/inference/grasp_entropy.hpp"
#include "agdds/inference/langevin.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "inference_test_scenes.hpp"

namespace agdds::inference {
namespace {

// A discrete family of 6 grasps, p_k(w) proportional to exp(-E_k(w)), with h_k(w) in (0, log 2).
struct DiscreteFamily {
  double E(int k, double w) const { return 0.3 * k * w + 0.1 * (k % 3) * w * w + 0.2 * k; }
  double dE(int k, double w) const { return 0.3 * k + 0.2 * (k % 3) * w; }
  double h(int k, double w) const { return binary_entropy(1.0 / (1.0 + std::exp(-(0.5 * k - 1.0) - 0.7 * w))); }
  double dh(int k, double w) const {
    const double p = 1.0 / (1.0 + std::exp(-(0.5 * k - 1.0) - 0.7 * w));
    return binary_entropy_derivative(p) * p * (1 - p) * 0.7;
  }
  std::vector<double> probabilities(double w) const {
    std::vector<double> p(6);
    double z = 0.0;
    for (int k = 0; k < 6; ++k) z += p[k] = std::exp(-E(k, w));
    for (double& x : p) x /= z;
    return p;
  }
  double eta(double w) const {
    const std::vector<double> p = probabilities(w);
    double e = 0.0;
    for (int k = 0; k < 6; ++k) e += p[k] * h(k, w);
    return e;
  }
};

TEST(GraspEntropy, GivenADiscreteFamilyThenTheGradientIsExact) {
  const DiscreteFamily f;
  for (double w : {-0.5, 0.0, 0.8}) {
    std::vector<double> h(6);
    for (int k = 0; k < 6; ++k) h[k] = f.h(k, w);
    const EntropyGradientWeights c = entropy_gradient_weights(h, f.probabilities(w));
    double grad = 0.0, wrong_sign = 0.0, mean_dE = 0.0;
    for (int k = 0; k < 6; ++k) {
      grad += c.on_entropy_gradient[k] * f.dh(k, w) + c.on_energy_gradient[k] * f.dE(k, w);
      mean_dE += c.on_entropy_gradient[k] * f.dE(k, w);
    }
    wrong_sign = grad - 2.0 * c.eta * mean_dE;  // the minus on E[h] E[grad E]
    const double fd = (f.eta(w + 1e-6) - f.eta(w - 1e-6)) / 2e-6;
    EXPECT_NEAR(c.eta, f.eta(w), 1e-14);
    EXPECT_NEAR(grad, fd, 1e-8) << "w " << w;
    EXPECT_GT(std::abs(wrong_sign - fd), 0.05) << "the sign test needs E[h] E[grad E] != 0";
  }
}

// E(g; w) = (e^w / 2) x1^2 + (x2^2 + x3^2) / 2 + |log R|^2 / 2 with x = 8 t: x1 ~ N(0, e^-w).
// h(g; w) = (1 + w / 2) exp(-x1^2 / 2), so eta(w) = (1 + w / 2) sqrt(e^w / (1 + e^w)).
struct ScaleFamily {
  double w;
  double operator()(const Pose& g, double, Vector6d* grad, int) const {
    const Eigen::Vector3d x = 8.0 * g.translation();
    const Eigen::Vector3d r = geometry::so3_log(g.linear());
    if (grad) {
      grad->head<3>() = 8.0 * Eigen::Vector3d(std::exp(w) * x.x(), x.y(), x.z());
      grad->tail<3>() = r;
    }
    return 0.5 * (std::exp(w) * x.x() * x.x() + x.y() * x.y() + x.z() * x.z() + r.squaredNorm());
  }
  double h(const Pose& g) const { return (1.0 + 0.5 * w) * std::exp(-0.5 * std::pow(8.0 * g.translation().x(), 2)); }
  double dh_dw(const Pose& g) const { return 0.5 * std::exp(-0.5 * std::pow(8.0 * g.translation().x(), 2)); }
  double dE_dw(const Pose& g) const { return 0.5 * std::exp(w) * std::pow(8.0 * g.translation().x(), 2); }
};

LangevinSettings exact_sampler_settings() {
  LangevinSettings s;  // noise_scale 1 and no fit phase: the annealed samples follow exp(-E)
  s.sample_count = 6000;
  s.noise_scale = 1.0;
  s.fit_steps = 0;
  s.seed = 2024;
  return s;
}

double sampled_eta(double w, splat::ThreadPool& pool) {
  const ScaleFamily f{w};
  const LangevinResult r = run_langevin(exact_sampler_settings(), f, pool);
  double eta = 0.0;
  for (const Pose& g : r.grasps) eta += f.h(g) / r.grasps.size();
  return eta;
}

TEST(GraspEntropy, GivenLangevinSamplesThenScoreGradientMatchesCommonRandomNumberDifferences) {
  splat::ThreadPool pool(2);
  const double w = 0.0;
  const ScaleFamily f{w};
  const LangevinResult r = run_langevin(exact_sampler_settings(), f, pool);
  std::vector<double> h;
  for (const Pose& g : r.grasps) h.push_back(f.h(g));
  const EntropyGradientWeights c = entropy_gradient_weights(h, std::vector<double>(h.size(), 1.0));
  double score = 0.0;
  for (size_t i = 0; i < h.size(); ++i)
    score += c.on_entropy_gradient[i] * f.dh_dw(r.grasps[i]) + c.on_energy_gradient[i] * f.dE_dw(r.grasps[i]);
  const double eps = 1e-3;
  const double crn = (sampled_eta(w + eps, pool) - sampled_eta(w - eps, pool)) / (2 * eps);
  const double exact = 0.5 * std::sqrt(0.5) + 0.25 / (2.0 * std::sqrt(0.5));  // d eta / dw at w = 0: 0.530
  std::printf("eta %.4f (exact %.4f), d eta/dw: score %.4f, common random numbers %.4f, exact %.4f\n", c.eta,
              std::sqrt(0.5), score, crn, exact);
  EXPECT_NEAR(c.eta, std::sqrt(0.5), 0.01);
  EXPECT_NEAR(score, exact, 0.03);
  EXPECT_NEAR(crn, exact, 0.03);
  EXPECT_NEAR(score, crn, 0.04);
}

TEST(GraspEntropy, GivenTheGraspModelThenPointGradientsAreThoseOfTheSurrogate) {
  GraspEnergyArchitecture a;
  a.hidden_units = 24;
  const GraspEnergyModel m(a, 8);
  const ScenePoints s = test::synthetic_scene(48, 48);
  const std::vector<Pose> grasps = test::grasps_near_target(12, 3);
  const double sigma = 0.05;
  splat::ThreadPool pool(2);
  const GraspEntropyGradient r = grasp_entropy_gradient(m, s, m.make_index(s), grasps, sigma, pool);
  // Surrogate with the coefficients held: S = sum_i h_i / N + sum_i c_i E_i, c_i = (eta - h_i) / N.
  const EntropyGradientWeights c = entropy_gradient_weights(r.entropy, std::vector<double>(grasps.size(), 1.0));
  auto surrogate = [&](const ScenePoints& p) {
    const ScenePointIndex index = m.make_index(p);
    GraspEnergyWorkspace ws(m.architecture());
    double v = 0.0;
    for (size_t i = 0; i < grasps.size(); ++i) {
      const GraspEvaluation e = evaluate_grasp(m, index, grasps[i], sigma, false, ws);
      v += c.on_entropy_gradient[i] * e.head.entropy + c.on_energy_gradient[i] * e.head.energy_success;
    }
    return v;
  };
  const double h = 1e-7;
  const double scale = std::max(r.d_eta_d_target.cwiseAbs().maxCoeff(), r.d_eta_d_background.cwiseAbs().maxCoeff());
  ASSERT_GT(scale, 0.0);
  for (int set = 0; set < 2; ++set)
    for (int j = 0; j < 48; j += 3)
      for (int k = 0; k < 3; ++k) {
        ScenePoints p = s, n = s;
        (set == 0 ? p.target : p.background)(k, j) += h;
        (set == 0 ? n.target : n.background)(k, j) -= h;
        const double fd = (surrogate(p) - surrogate(n)) / (2 * h);
        EXPECT_NEAR((set == 0 ? r.d_eta_d_target : r.d_eta_d_background)(k, j), fd, 1e-6 * scale);
      }
  splat::ThreadPool one(1);
  const GraspEntropyGradient single = grasp_entropy_gradient(m, s, m.make_index(s), grasps, sigma, one);
  EXPECT_EQ(single.eta, r.eta);
  EXPECT_EQ(single.d_eta_d_target, r.d_eta_d_target);
  EXPECT_EQ(single.d_eta_d_background, r.d_eta_d_background);
}

TEST(GraspEntropy, BadInputIsRefused) {
  EXPECT_THROW(entropy_gradient_weights({}, {}), std::invalid_argument);
  EXPECT_THROW(entropy_gradient_weights({0.1}, {0.0}), std::invalid_argument);
  const GraspEnergyModel m(GraspEnergyArchitecture{}, 8);
  const ScenePoints s = test::synthetic_scene(8, 8);
  splat::ThreadPool pool(1);
  EXPECT_THROW(grasp_entropy_gradient(m, s, m.make_index(s), {}, 0.05, pool), std::invalid_argument);
  EXPECT_THROW(grasp_entropy_gradient(m, s, m.make_index(test::synthetic_scene(9, 8)), {Pose::Identity()}, 0.05, pool),
               std::invalid_argument);
}

}  // namespace
}  // namespace agdds::inference
