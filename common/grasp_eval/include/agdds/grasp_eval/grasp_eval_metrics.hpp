#pragma once
// The figures of the grasp model's evaluation (docs/grasp_model.md, Evaluation; the columns of the
// seed paper's Table 5): average precision of p_S, the binned calibration error, and the distances
// between a set of sampled grasps and a set of labelled successful grasps.

#include <vector>

#include "agdds/geometry/se3.hpp"

namespace agdds::grasp_eval {

/// Average precision of `scores` for the binary `positive` labels, as scikit-learn's
/// average_precision_score: grasps sorted by score (highest first), AP = sum over distinct score
/// thresholds of (R_k - R_{k-1}) P_k, where a threshold takes every grasp with a score >= it (tied
/// scores form one step). NaN when there is no positive. Precondition: same sizes
/// (std::invalid_argument).
double average_precision(const std::vector<double>& scores, const std::vector<bool>& positive);

/// Area under the ROC curve of `scores` for `positive`: the probability that a random positive
/// scores above a random negative, ties counting one half (Mann-Whitney). 0.5 means the scores do
/// not rank the labels at all. NaN without a positive or a negative. Precondition: same sizes
/// (std::invalid_argument).
double roc_auc(const std::vector<double>& scores, const std::vector<bool>& positive);

struct CalibrationBin {
  int count = 0;
  double mean_confidence = 0.0;  ///< mean p of the bin (0 when empty)
  double accuracy = 0.0;         ///< fraction of successes in the bin (0 when empty)
};

struct Calibration {
  std::vector<CalibrationBin> bins;  ///< bin b covers [b/B, (b+1)/B), the last one includes 1
  int count = 0;
  double expected_calibration_error = 0.0;  ///< sum_b |B_b|/n |acc_b - conf_b|; NaN when n = 0
};

/// Equal-width bins over [0, 1]; p goes to bin min(floor(p B), B - 1). Preconditions
/// (std::invalid_argument): same sizes, bin_count >= 1, every p in [0, 1].
Calibration calibrate(const std::vector<double>& p_success, const std::vector<bool>& succeeded, int bin_count = 15);

/// Rotation between two grasps in degrees: the angle of R_a^T R_b, or of R_a^T R_b Rz(pi) when that
/// is smaller (the parallel-jaw hand is the same grasp turned half a turn about its approach axis).
double grasp_angle_deg(const geometry::Pose& a, const geometry::Pose& b);
/// Distance between the tcp positions in centimetres.
double grasp_translation_cm(const geometry::Pose& a, const geometry::Pose& b);

struct SetDistance {
  double angle_deg = 0.0;
  double translation_cm = 0.0;
};

/// Mean over `from` of the distance to the nearest grasp of `to`, each metric minimised on its own
/// (the nearest in angle and the nearest in translation may be different grasps). Accuracy of
/// samples: from = samples, to = successful labels; recall: the other way round. NaN in both when
/// either set is empty.
SetDistance mean_nearest_distance(const std::vector<geometry::Pose>& from, const std::vector<geometry::Pose>& to);

}  // namespace agdds::grasp_eval
