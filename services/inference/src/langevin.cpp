#include "agdds/inference/langevin.hpp"

#include <cmath>
#include <exception>
#include <random>
#include <stdexcept>
#include <string>

#include "agdds/grasp/se3_noise.hpp"
#include "agdds/splat/thread_pool.hpp"

namespace agdds::inference {
namespace {
constexpr int kMaxFitHalvings = 30;  ///< 2^-30 of a step: past that the sample stays where it is
}  // namespace

void LangevinSettings::validate() const {
  auto fail = [](const std::string& why) { throw std::invalid_argument("LangevinSettings: " + why); };
  if (sample_count < 1) fail("sample_count must be >= 1");
  if (annealed_steps < 0 || fit_steps < 0) fail("step counts must be >= 0");
  if (!(sigma_base > 0.0 && sigma_base < 1.0)) fail("sigma_base must be in (0, 1)");
  if (!(min_phase > 0.0) || !std::isfinite(min_phase)) fail("min_phase must be > 0");
  for (double v : {base_step, noise_scale, fit_step_max, fit_step_min, initial_translation_sigma_m})
    if (!(v >= 0.0) || !std::isfinite(v)) fail("step sizes, noise scale and initial spread must be finite and >= 0");
  if (!(translation_scale > 0.0) || !std::isfinite(translation_scale)) fail("translation_scale must be > 0");
  if (!initial_centre_m.allFinite()) fail("initial_centre_m must be finite");
}

double langevin_sigma(double phase, double b) {
  return std::sqrt((std::pow(b, 2.0 * phase) - 1.0) / (2.0 * std::log(b)));
}

LangevinResult run_langevin(const LangevinSettings& s, const LangevinEnergy& energy, splat::ThreadPool& pool) {
  s.validate();
  const int N = s.sample_count;
  LangevinResult r;
  r.grasps.resize(N);
  r.annealed_grasps.resize(N);
  r.energies.resize(N);
  const double sigma_min = langevin_sigma(s.min_phase, s.sigma_base);
  r.final_sigma = sigma_min;
  // An exception must not leave a pool thread: keep it per sample, rethrow the first after the loop.
  std::vector<std::exception_ptr> errors(N);
  pool.parallel_for(N, [&](int i, int thread) {
   try {
    std::mt19937_64 rng(grasp::sample_stream_seed(s.seed, static_cast<std::uint64_t>(i)));
    grasp::Pose g = grasp::Pose::Identity();
    g.linear() = grasp::uniform_rotation(rng);
    g.translation() = s.initial_centre_m + s.initial_translation_sigma_m * grasp::standard_normal6(rng).head<3>();
    grasp::Vector6d gradient;
    auto evaluate = [&](const grasp::Pose& at, double sigma, grasp::Vector6d& grad, int k) {
      grad.setZero();
      const double e = energy(at, sigma, &grad, thread);
      if (!std::isfinite(e) || !grad.allFinite())
        throw std::runtime_error("run_langevin: non-finite energy or gradient at sample " + std::to_string(i) +
                                 ", step " + std::to_string(k));
      return e;
    };
    auto descent = [&](const grasp::Pose& from, const grasp::Vector6d& grad, double c) {
      return grasp::apply_grasp_step(from, -0.5 * c * grasp::to_scaled_tangent(grad, s.translation_scale),
                                     s.translation_scale);
    };
    for (int k = 0; k < s.annealed_steps; ++k) {
      const double phase = static_cast<double>(s.annealed_steps - k) / s.annealed_steps + s.min_phase;
      const double sigma = langevin_sigma(phase, s.sigma_base);
      const double c = s.base_step * sigma * sigma / (sigma_min * sigma_min);
      evaluate(g, sigma, gradient, k);
      g = grasp::apply_grasp_step(g, -0.5 * c * grasp::to_scaled_tangent(gradient, s.translation_scale) +
                                         std::sqrt(c) * s.noise_scale * grasp::standard_normal6(rng),
                                  s.translation_scale);
    }
    r.annealed_grasps[i] = g;
    if (s.fit_steps == 0) {
      r.grasps[i] = g;
      r.energies[i] = energy(g, sigma_min, nullptr, thread);
      return;
    }
    // Fit phase: noise-free descent that never raises the energy. A step that would is retried at
    // half the size, and the sample keeps the smaller size. The reference's c (up to 0.1) suits a
    // soft energy, but a model trained by denoising score matching has a curvature of about
    // 1 / sigma_min^2 (~1000 in x8 units) at the last noise level, where c/2 = 0.05 overshoots 50
    // times over; hence the smaller default steps, and the halving as the safeguard
    // (docs/grasp_model.md, Sampler).
    double e = evaluate(g, sigma_min, gradient, s.annealed_steps), size = 1.0;
    grasp::Vector6d trial_gradient;
    for (int k = 0; k < s.fit_steps; ++k) {
      const double c = std::max(s.fit_step_max * std::cos(0.5 * M_PI * k / s.fit_steps), s.fit_step_min);
      for (int halvings = 0; halvings <= kMaxFitHalvings; ++halvings) {
        const grasp::Pose trial = descent(g, gradient, c * size);
        const double e_trial = evaluate(trial, sigma_min, trial_gradient, s.annealed_steps + k);
        if (e_trial <= e) {
          g = trial, e = e_trial, gradient = trial_gradient;
          break;
        }
        size *= 0.5;
      }
    }
    r.grasps[i] = g;
    r.energies[i] = e;
   } catch (...) {
    errors[i] = std::current_exception();
   }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return r;
}

}  // namespace agdds::inference
