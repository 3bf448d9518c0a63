#pragma once
// Fits the readout p_S' = sigmoid(scale * logit(p_S) + bias) (inference::ProbabilityCalibration)
// to executed grasps: Platt scaling on the model's own samples, whose p_S the training labels
// do not calibrate (docs/grasp_model.md, Calibration).

#include <string>
#include <vector>

#include "agdds/inference/grasp_probability_head.hpp"

namespace agdds::grasp_training {

struct CalibrationFit {
  inference::ProbabilityCalibration calibration;
  double log_loss_before = 0.0, log_loss_after = 0.0;  ///< mean negative log-likelihood
  int iterations = 0;
};

/// Maximum likelihood of the outcomes under sigmoid(scale * logit(p) + bias), by Newton's method
/// with a step-halving line search (deterministic). p is clamped to [1e-9, 1 - 1e-9]. Throws
/// std::invalid_argument for different sizes, fewer than 2 samples, a p outside [0, 1] or not
/// finite, or outcomes that are all equal (no finite maximum). A fit with scale <= 0 (p_S ranked
/// the outcomes backwards) throws std::runtime_error: a calibration must keep the order.
CalibrationFit fit_probability_calibration(const std::vector<double>& p_success, const std::vector<bool>& succeeded);

/// sigmoid(scale * logit(p) + bias), p clamped as in the fit: the readout applied to a stored p_S.
double apply_calibration(const inference::ProbabilityCalibration& calibration, double p);

}  // namespace agdds::grasp_training
