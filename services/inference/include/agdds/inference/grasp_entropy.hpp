#pragma once
// Grasp entropy and its gradient over the scene points (docs/method.md, grasp entropy).
//   h(g, w)  = binary entropy of p_S(g, w)
//   eta(w)   = E_{p(g|w)}[h],   p(g|w) proportional to exp(-E(g, w)), E = E_S (the sampling energy)
//   grad eta = E[grad h] - E[h grad E] + E[h] E[grad E]   (PLUS on the last term: grad log Z = -E[grad E])
// With sample weights w_i (1/N for N samples) this is
//   grad eta = sum_i w_i grad h_i + sum_i w_i (eta - h_i) grad E_i,
// so each sample contributes one backward of the model with upstream
//   w_i (dh/da + (eta - h_i) dE_S/da) on its logits.

#include <vector>

#include "agdds/inference/grasp_energy_model.hpp"

namespace agdds::inference {

/// eta and the per-sample coefficients of the score-function gradient for weights w_i.
struct EntropyGradientWeights {
  double eta = 0.0;
  std::vector<double> on_entropy_gradient;  ///< w_i, the coefficient of grad h_i
  std::vector<double> on_energy_gradient;   ///< w_i (eta - h_i), the coefficient of grad E_i
};

/// Preconditions (std::invalid_argument): same sizes, at least one sample, weights >= 0 with a
/// positive sum (they are normalised here), every value finite.
EntropyGradientWeights entropy_gradient_weights(const std::vector<double>& entropy, const std::vector<double>& weights);

/// Result of grasp_entropy_gradient.
struct GraspEntropyGradient {
  double eta = 0.0;
  std::vector<double> entropy;         ///< h_i per sample
  std::vector<double> p_success;       ///< p_S per sample
  std::vector<double> energy_success;  ///< E_S per sample
  Eigen::Matrix3Xd d_eta_d_target;      ///< 3 x N_target
  Eigen::Matrix3Xd d_eta_d_background;  ///< 3 x N_background
};

/// eta over the samples `centre_T_tcp` (held fixed: the Langevin output) at noise level sigma,
/// and its gradient with respect to every target and background point of `points`. `index` must
/// be model.make_index(points). Samples are processed in fixed chunks of 16 whose partial
/// gradients are summed in chunk order: bitwise the same result for any thread count.
/// Preconditions (std::invalid_argument): at least one sample, sigma > 0, valid poses.
GraspEntropyGradient grasp_entropy_gradient(const GraspEnergyModel& model, const ScenePoints& points,
                                            const ScenePointIndex& index, const std::vector<Pose>& centre_T_tcp,
                                            double sigma, splat::ThreadPool& pool);

}  // namespace agdds::inference
