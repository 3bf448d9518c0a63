#pragma once
// From the two logits (a_S, a_F) to the calibrated probabilities, the energies and the entropy,
// exactly as docs/method.md (grasp model, grasp entropy), with the partial derivatives the
// backward needs. Computed in log space (no epsilon inside the logarithms).

#include <string>

namespace agdds::inference {

/// Which probability head turns the logits into p_S, p_F.
enum class ProbabilityHead {
  /// The paper's: p_S = e^{a_S} / (e^{a_S} + e^{a_F} + 2), p_F likewise (mass 2/(...) is "neither").
  kUnnormalized = 0,
  /// The ablation: p_S = (e^{a_S} + 1) / (e^{a_S} + e^{a_F} + 2), p_F likewise (p_S + p_F = 1).
  kNormalized = 1,
};

const char* to_string(ProbabilityHead head);

/// A monotone readout of p_S fitted after training on the model's own executed samples
/// (agdds_calibrate_grasp_model; docs/grasp_model.md, Calibration):
/// p_S' = sigmoid(scale * logit(p_S) + bias). The sampling energies are not changed by it.
struct ProbabilityCalibration {
  double scale = 1.0;  ///< > 0 (keeps the order of the grasps)
  double bias = 0.0;
  std::string fitted_on;  ///< what it was fitted on (kept in the weights file; not used here)
  bool identity() const { return scale == 1.0 && bias == 0.0; }
  /// Empty when usable, else why not (scale not finite and > 0, bias not finite).
  std::string problem() const;
};

/// Everything of one grasp that follows from its logits and the log-temperature T.
struct GraspHeadOutput {
  double p_success = 0.0, p_failure = 0.0;
  double log_p_success = 0.0, log_p_failure = 0.0;
  double energy_success = 0.0;  ///< E_S = -e^T log p_S (the sampling energy)
  double energy_failure = 0.0;  ///< E_F = -e^T log p_F
  double entropy = 0.0;         ///< h = binary entropy of p_S (nats)
  // Partial derivatives with respect to (a_S, a_F) and T.
  double d_log_p_success_d_a[2] = {0, 0};
  double d_log_p_failure_d_a[2] = {0, 0};
  double d_energy_success_d_a[2] = {0, 0};
  double d_energy_failure_d_a[2] = {0, 0};
  double d_p_success_d_a[2] = {0, 0};
  double d_entropy_d_a[2] = {0, 0};
  double d_energy_success_d_log_temperature = 0.0;  ///< = E_S
  double d_energy_failure_d_log_temperature = 0.0;  ///< = E_F
};

/// The head at logits (a_S, a_F) and log-temperature T. Any finite inputs are valid. With a
/// calibration, p_success, entropy and their partials are those of the calibrated p_S; the
/// energies, log-probabilities and p_failure stay the head's.
GraspHeadOutput evaluate_head(double a_success, double a_failure, double log_temperature, ProbabilityHead head,
                              const ProbabilityCalibration& calibration = {});

/// Binary entropy -p log p - (1-p) log(1-p) in nats (0 at p = 0 or 1) and its derivative log((1-p)/p).
double binary_entropy(double p);
double binary_entropy_derivative(double p);

}  // namespace agdds::inference
