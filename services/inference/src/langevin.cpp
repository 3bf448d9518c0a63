#include "agdds/inference/langevin.hpp"

#include <cmath>
#include <exception>
#include <random>
#include <stdexcept>
#include <string>

#include "agdds/grasp/se3_noise.hpp"
#include "agdds/splat/thread_pool.hpp"

namespace agdds::inference {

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
    auto step = [&](double sigma, double c, bool noisy, int k) {
      gradient.setZero();
      const double e = energy(g, sigma, &gradient, thread);
      if (!std::isfinite(e) || !gradient.allFinite())
        throw std::runtime_error("run_langevin: non-finite energy or gradient at sample " + std::to_string(i) +
                                 ", step " + std::to_string(k));
      grasp::Vector6d delta = -0.5 * c * grasp::to_scaled_tangent(gradient, s.translation_scale);
      if (noisy) delta += std::sqrt(c) * s.noise_scale * grasp::standard_normal6(rng);
      g = grasp::apply_grasp_step(g, delta, s.translation_scale);
    };
    for (int k = 0; k < s.annealed_steps; ++k) {
      const double phase = static_cast<double>(s.annealed_steps - k) / s.annealed_steps + s.min_phase;
      const double sigma = langevin_sigma(phase, s.sigma_base);
      step(sigma, s.base_step * sigma * sigma / (sigma_min * sigma_min), true, k);
    }
    r.annealed_grasps[i] = g;
    for (int k = 0; k < s.fit_steps; ++k) {
      const double c = std::max(s.fit_step_max * std::cos(0.5 * M_PI * k / s.fit_steps), s.fit_step_min);
      step(sigma_min, c, false, s.annealed_steps + k);
    }
    r.grasps[i] = g;
    r.energies[i] = energy(g, sigma_min, nullptr, thread);
   } catch (...) {
    errors[i] = std::current_exception();
   }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return r;
}

}  // namespace agdds::inference
