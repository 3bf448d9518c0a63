// Annealed Langevin on SE(3): seeded and thread-count independent; on a quadratic energy the
// fitted samples reach the minimum and the annealed samples have the spread the schedule implies.

#include <gtest/gtest.h>

#include <cmath>

#include "agdds/inference/langevin.hpp"
#include "agdds/splat/thread_pool.hpp"

namespace agdds::inference {
namespace {

using grasp::Pose;
using grasp::Vector6d;

// E = (k/2) |s (t - t0)|^2 + (k/2) |log(R R0^T)|^2 with s the translation scale; its gradient in
// the sampler's convention is (k s^2 (t - t0), k log(R R0^T)) (J_l^{-T}(w) w = w).
struct QuadraticEnergy {
  double k = 4.0;
  double scale = grasp::kReferenceTranslationScale;
  Eigen::Vector3d t0 = Eigen::Vector3d(0.01, -0.02, 0.03);
  Eigen::Matrix3d R0 = geometry::so3_exp(Eigen::Vector3d(0.3, -0.2, 0.5));
  double operator()(const Pose& g, double, Vector6d* grad, int) const {
    const Eigen::Vector3d dt = scale * (g.translation() - t0);
    const Eigen::Vector3d w = geometry::so3_log(g.linear() * R0.transpose());
    if (grad) {
      grad->head<3>() = k * scale * dt;
      grad->tail<3>() = k * w;
    }
    return 0.5 * k * (dt.squaredNorm() + w.squaredNorm());
  }
};

TEST(Langevin, ReferenceScheduleNoiseLevels) {
  // sigma(1) = sqrt(0.75 / (2 ln 2)); sigma(1e-3)^2 ~ 1e-3.
  EXPECT_NEAR(langevin_sigma(1.0, 0.5), std::sqrt(0.75 / (2 * std::log(2.0))), 1e-15);
  EXPECT_NEAR(langevin_sigma(1e-3, 0.5) * langevin_sigma(1e-3, 0.5), 1e-3, 1e-6);
}

TEST(Langevin, SameSeedSameGraspsForAnyThreadCount) {
  LangevinSettings s;
  s.sample_count = 40;
  s.annealed_steps = 20;
  s.fit_steps = 10;
  s.seed = 77;
  const QuadraticEnergy e;
  std::vector<LangevinResult> runs;
  for (int threads : {1, 2, 3}) {
    splat::ThreadPool pool(threads);
    runs.push_back(run_langevin(s, e, pool));
  }
  for (int i = 0; i < s.sample_count; ++i) {
    EXPECT_EQ(runs[0].grasps[i].matrix(), runs[1].grasps[i].matrix());
    EXPECT_EQ(runs[0].grasps[i].matrix(), runs[2].grasps[i].matrix());
    EXPECT_EQ(runs[0].energies[i], runs[2].energies[i]);
  }
  s.seed = 78;
  splat::ThreadPool pool(1);
  EXPECT_NE(run_langevin(s, e, pool).grasps[0].matrix(), runs[0].grasps[0].matrix());
}

TEST(Langevin, GivenAQuadraticEnergyThenFittedSamplesReachTheMinimum) {
  LangevinSettings s;  // reference N = 512, T = 100, T_fit = 50
  s.fit_step_max = 0.1, s.fit_step_min = 1e-3;  // the reference's fit steps: this energy is soft
  const QuadraticEnergy e;
  splat::ThreadPool pool(2);
  const LangevinResult r = run_langevin(s, e, pool);
  double worst_t_m = 0.0, worst_rot = 0.0;
  for (const Pose& g : r.grasps) {
    worst_t_m = std::max(worst_t_m, (g.translation() - e.t0).norm());
    worst_rot = std::max(worst_rot, geometry::so3_log(g.linear() * e.R0.transpose()).norm());
  }
  EXPECT_LT(worst_t_m, 2e-4);  // 0.2 mm
  EXPECT_LT(worst_rot, 2e-3);  // 0.1 degree
}

// As stiff as an energy trained by denoising score matching: curvature 1 / sigma^2 at noise level
// sigma (x8 units), about 1000 at the last level, where the reference's fit step c = 0.1 would
// multiply the distance to the minimum by 1 - 0.05 * 1000 = -49 per step.
struct ScoreMatchingStiffEnergy {
  QuadraticEnergy quadratic;
  double operator()(const Pose& g, double sigma, Vector6d* grad, int thread) const {
    QuadraticEnergy q = quadratic;
    q.k = 1.0 / (sigma * sigma);
    return q(g, sigma, grad, thread);
  }
};

TEST(Langevin, GivenAnEnergyAsStiffAsAScoreMatchingOneThenTheFitPhaseStillReachesTheMinimum) {
  LangevinSettings s;  // reference schedule and fit steps: only the halving keeps them stable
  s.fit_step_max = 0.1, s.fit_step_min = 1e-3;
  s.sample_count = 64;
  const ScoreMatchingStiffEnergy e;
  splat::ThreadPool pool(2);
  const LangevinResult r = run_langevin(s, e, pool);
  double worst_t_m = 0.0, worst_rot = 0.0, worst_annealed_t_m = 0.0;
  for (int i = 0; i < s.sample_count; ++i) {
    const Pose& g = r.grasps[i];
    worst_t_m = std::max(worst_t_m, (g.translation() - e.quadratic.t0).norm());
    worst_rot = std::max(worst_rot, geometry::so3_log(g.linear() * e.quadratic.R0.transpose()).norm());
    worst_annealed_t_m = std::max(worst_annealed_t_m, (r.annealed_grasps[i].translation() - e.quadratic.t0).norm());
    EXPECT_LE(r.energies[i], e(r.annealed_grasps[i], langevin_sigma(s.min_phase, s.sigma_base), nullptr, 0))
        << "the fit phase never raises the energy";
  }
  EXPECT_GT(worst_annealed_t_m, 2e-3) << "the annealed samples are spread: the fit phase has work to do";
  EXPECT_LT(worst_t_m, 2e-4);  // 0.2 mm
  EXPECT_LT(worst_rot, 2e-3);  // 0.1 degree
}

TEST(Langevin, GivenAQuadraticEnergyThenAnnealedSamplesHaveTheScheduledSpread) {
  LangevinSettings s;
  s.sample_count = 3000;
  s.fit_steps = 0;
  const QuadraticEnergy e;
  // Linear dynamics per translation coordinate (scaled units): v <- (1 - c k / 2)^2 v + c noise^2.
  double v = std::pow(s.initial_translation_sigma_m * s.translation_scale, 2);
  const double sigma_min = langevin_sigma(s.min_phase, s.sigma_base);
  for (int k = 0; k < s.annealed_steps; ++k) {
    const double sigma = langevin_sigma(double(s.annealed_steps - k) / s.annealed_steps + s.min_phase, s.sigma_base);
    const double c = s.base_step * sigma * sigma / (sigma_min * sigma_min);
    v = std::pow(1.0 - 0.5 * c * e.k, 2) * v + c * s.noise_scale * s.noise_scale;
  }
  // About noise^2 / k = 0.0625: the sampler draws from exp(-E / noise^2).
  EXPECT_NEAR(v, s.noise_scale * s.noise_scale / e.k, 0.005);
  splat::ThreadPool pool(2);
  const LangevinResult r = run_langevin(s, e, pool);
  double sum_t = 0.0, sum_rot = 0.0;
  for (const Pose& g : r.annealed_grasps) {
    sum_t += (s.translation_scale * (g.translation() - e.t0)).squaredNorm();
    sum_rot += geometry::so3_log(g.linear() * e.R0.transpose()).squaredNorm();
  }
  const double var_t = sum_t / (3.0 * s.sample_count), var_rot = sum_rot / (3.0 * s.sample_count);
  EXPECT_NEAR(var_t / v, 1.0, 0.06);    // 9000 coordinates: ~1.5 % standard error
  EXPECT_NEAR(var_rot / v, 1.0, 0.12);  // SO(3) is only close to linear at 0.25 rad
}

TEST(Langevin, BadSettingsAndNonFiniteEnergiesAreRefused) {
  splat::ThreadPool pool(2);
  LangevinSettings s;
  s.sample_count = 0;
  EXPECT_THROW(run_langevin(s, QuadraticEnergy{}, pool), std::invalid_argument);
  s.sample_count = 4;
  s.sigma_base = 1.5;
  EXPECT_THROW(run_langevin(s, QuadraticEnergy{}, pool), std::invalid_argument);
  s.sigma_base = 0.5;
  const LangevinEnergy nan_energy = [](const Pose&, double, Vector6d*, int) { return NAN; };
  EXPECT_THROW(run_langevin(s, nan_energy, pool), std::runtime_error);
}

}  // namespace
}  // namespace agdds::inference

#include "agdds/inference/grasp_sampling.hpp"
#include "inference_test_scenes.hpp"

namespace agdds::inference {
namespace {

TEST(Langevin, GivenTheGraspModelThenSamplesAreTheSameForOneAndTwoThreads) {
  const GraspEnergyModel m(GraspEnergyArchitecture{}, 5);
  const ScenePoints s = test::synthetic_scene(256, 256);
  const ScenePointIndex index = m.make_index(s);
  LangevinSettings settings;
  settings.sample_count = 16;
  settings.annealed_steps = 10;
  settings.fit_steps = 5;
  splat::ThreadPool one(1), two(2);
  const LangevinResult a = sample_grasps(m, index, settings, one), b = sample_grasps(m, index, settings, two);
  for (int i = 0; i < settings.sample_count; ++i) {
    EXPECT_EQ(a.grasps[i].matrix(), b.grasps[i].matrix());
    EXPECT_EQ(a.energies[i], b.energies[i]);
    EXPECT_TRUE(std::isfinite(a.energies[i]));
  }
}

}  // namespace
}  // namespace agdds::inference
