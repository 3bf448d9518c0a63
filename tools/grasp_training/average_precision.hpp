#pragma once
// Ranking and calibration measures of the grasp model's probabilities (docs/grasp_model.md,
// Training): the differentiable quantised average precision of the training loss (Revaud et al.
// 2019, the authors' DirichletAPLoss: 25 bins on [0, 1] with triangular soft assignment), the exact
// average precision and the expected calibration error used for validation.

#include <cstdint>
#include <vector>

namespace agdds::grasp_training {

/// Quantised AP of `scores` (each in [0, 1]) with `positive` marking the positives:
/// bins b_m = m / (M - 1), soft count delta_m(x) = max(0, 1 - |x - b_m| (M - 1)); from the top bin
/// down, precision P_m = sum_{m' >= m} n+_{m'} / sum_{m' >= m} n_{m'} and recall step
/// r_m = n+_m / N+; AP = sum_m P_m r_m. Writes dAP/dscore_i into *d_scores when non-null (the
/// derivative of the piecewise-linear assignment; at a kink, the one from above).
/// Preconditions (std::invalid_argument): equal sizes, bin_count >= 2. No positive: AP = 0, gradient 0.
double quantized_average_precision(const std::vector<double>& scores, const std::vector<std::uint8_t>& positive,
                                   int bin_count, std::vector<double>* d_scores);

/// Exact average precision (the mean of the precision at each positive when ranked by score,
/// ties broken by input order after positives: pessimistic for the model). 0 without positives.
double average_precision(const std::vector<double>& scores, const std::vector<std::uint8_t>& positive);

/// Expected calibration error with `bin_count` equal-width bins on [0, 1]: sum over bins of
/// (bin size / N) |mean probability - fraction positive|. 0 for no samples.
double expected_calibration_error(const std::vector<double>& probabilities, const std::vector<std::uint8_t>& positive,
                                  int bin_count = 15);

}  // namespace agdds::grasp_training
