#pragma once
// Annealed Langevin dynamics on SE(3) (docs/method.md, grasp model: sampling), generic over the
// energy so that it runs on toy energies in tests and on the grasp model in the service.
//
// Schedule (reference setting):
//   sigma(t) = sqrt((b^{2t} - 1) / (2 ln b)), b = sigma_base = 0.5
//   annealed: for k = 0..T-1, phase t_k = (T - k)/T + min_phase, step c_k = base_step sigma(t_k)^2 / sigma(min_phase)^2
//             delta = -(c_k / 2) grad E(g, sigma(t_k)) + sqrt(c_k) noise_scale eps,  eps ~ N(0, I_6)
//   fit:      for k = 0..T_fit-1 at phase min_phase, c_k = max(fit_step_max cos(pi/2 k/T_fit), fit_step_min)
//             (reference 0.1 and 1e-3; ours 1e-2 and 1e-4, see below),
//             delta = -(c_k / 2) grad E (no noise)   (the authors' fit phase), except that a step
//             which would raise E is retried at half the size and the sample keeps that size
//             (a DSM-trained energy is too stiff at sigma_min for c = 0.1: see langevin.cpp)
//   update:   R <- so3_exp(delta_rot) R, t <- t + delta_t / translation_scale   (grasp::apply_grasp_step)
// grad E is the gradient in the same tangent: the energy callback returns it in metres
// (dE/dt_m, dE/d delta_rot) and the sampler divides the translation part by translation_scale,
// i.e. it works in x8 units like the reference. Note: with noise_scale 0.5 the annealed phase at a
// fixed sigma samples exp(-E / noise_scale^2) = exp(-4 E), not exp(-E); the reference does this.
// Initial grasps: rotation uniform on SO(3); translation = initial_centre_m + N(0, initial_translation_sigma_m^2 I)
// (reference: N(0, I) in x8 units = 12.5 cm per axis around the target centre).
// Every sample has its own random stream (grasp::sample_stream_seed(seed, i)) and runs all its
// steps in one task, so results are bitwise the same for any thread count.

#include <cstdint>
#include <functional>
#include <vector>

#include "agdds/grasp/grasp_coordinates.hpp"

namespace agdds::splat {
class ThreadPool;
}

namespace agdds::inference {

struct LangevinSettings {
  int sample_count = 512;       ///< N (execution: 1024)
  int annealed_steps = 100;     ///< T (execution: 70)
  int fit_steps = 50;           ///< T_fit
  double sigma_base = 0.5;
  double min_phase = 1e-3;
  double base_step = 1e-3;
  double noise_scale = 0.5;
  // The reference's fit steps are 0.1 and 1e-3; ours are 10x smaller, which a score-matching
  // energy takes at sigma_min where the halving guards (langevin.cpp, docs/grasp_model.md).
  double fit_step_max = 1e-2;
  double fit_step_min = 1e-4;
  double translation_scale = grasp::kReferenceTranslationScale;
  double initial_translation_sigma_m = 1.0 / grasp::kReferenceTranslationScale;
  Eigen::Vector3d initial_centre_m = Eigen::Vector3d::Zero();  ///< in the energy's frame (centre: 0)
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the first setting out of range.
  void validate() const;
};

/// The noise level of phase t: sqrt((b^{2t} - 1) / (2 ln b)). Precondition 0 < b < 1 (unchecked).
double langevin_sigma(double phase, double sigma_base);

/// Energy of a grasp at noise level sigma; when gradient_m is not null, also writes dE/dpose into it
/// as (dE/dt_m, dE/d delta_rot) for the left perturbation R <- so3_exp(delta_rot) R.
/// Called concurrently from the pool's threads; thread_index in [0, pool.thread_count()) names a
/// thread-private slot (e.g. a GraspEnergyWorkspace).
using LangevinEnergy = std::function<double(const grasp::Pose& g, double sigma, grasp::Vector6d* gradient_m, int thread_index)>;

struct LangevinResult {
  std::vector<grasp::Pose> grasps;         ///< after the fit phase
  std::vector<grasp::Pose> annealed_grasps;  ///< after the annealed phase (before fitting)
  std::vector<double> energies;            ///< E at sigma(min_phase) of the final grasps
  double final_sigma = 0.0;                ///< sigma(min_phase)
};

/// Runs the sampler. Preconditions: settings.validate(); the energy returns finite values (a
/// non-finite energy or gradient throws std::runtime_error naming the sample and step).
LangevinResult run_langevin(const LangevinSettings& settings, const LangevinEnergy& energy, splat::ThreadPool& pool);

}  // namespace agdds::inference
