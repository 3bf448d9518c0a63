#include "average_precision.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace agdds::grasp_training {

double quantized_average_precision(const std::vector<double>& scores, const std::vector<std::uint8_t>& positive,
                                   int bin_count, std::vector<double>* d_scores) {
  if (scores.size() != positive.size()) throw std::invalid_argument("quantized_average_precision: sizes differ");
  if (bin_count < 2) throw std::invalid_argument("quantized_average_precision: bin_count < 2");
  const int n = static_cast<int>(scores.size());
  const int M = bin_count;
  const double inv_width = M - 1;  // 1 / bin spacing
  if (d_scores) d_scores->assign(n, 0.0);
  double n_positive = 0.0;
  for (int i = 0; i < n; ++i) n_positive += positive[i] ? 1.0 : 0.0;
  if (n_positive == 0.0) return 0.0;

  // Soft counts per bin; bin m's centre m / (M - 1). Each score touches at most two bins.
  std::vector<double> count(M, 0.0), count_positive(M, 0.0);
  auto assign = [&](double x, int m) { return std::max(0.0, 1.0 - std::abs(x - m / inv_width) * inv_width); };
  for (int i = 0; i < n; ++i) {
    const double x = std::clamp(scores[i], 0.0, 1.0);
    const int lo = std::clamp(static_cast<int>(std::floor(x * inv_width)), 0, M - 1);
    for (int m = lo; m <= std::min(lo + 1, M - 1); ++m) {
      const double w = assign(x, m);
      count[m] += w;
      if (positive[i]) count_positive[m] += w;
    }
  }
  // Cumulative from the top bin (m = M - 1) down.
  std::vector<double> cum(M, 0.0), cum_positive(M, 0.0);
  double c = 0.0, cp = 0.0;
  for (int m = M - 1; m >= 0; --m) {
    c += count[m];
    cp += count_positive[m];
    cum[m] = c;
    cum_positive[m] = cp;
  }
  double ap = 0.0;
  for (int m = 0; m < M; ++m)
    if (cum[m] > 0.0) ap += count_positive[m] * cum_positive[m] / cum[m];
  ap /= n_positive;
  if (!d_scores) return ap;

  // dAP/dn+_k = (1/N+) [P_k + sum_{m <= k} n+_m / N_m];  dAP/dn_k = -(1/N+) sum_{m <= k} n+_m N+_m / N_m^2
  // (N_m includes bin k exactly when m <= k).
  std::vector<double> d_count(M, 0.0), d_count_positive(M, 0.0);
  double acc_p = 0.0, acc_n = 0.0;
  for (int k = 0; k < M; ++k) {
    if (cum[k] > 0.0) {
      acc_p += count_positive[k] / cum[k];
      acc_n += count_positive[k] * cum_positive[k] / (cum[k] * cum[k]);
    }
    const double precision = cum[k] > 0.0 ? cum_positive[k] / cum[k] : 0.0;
    d_count_positive[k] = (precision + acc_p) / n_positive;
    d_count[k] = -acc_n / n_positive;
  }
  for (int i = 0; i < n; ++i) {
    if (scores[i] < 0.0 || scores[i] > 1.0) continue;  // clamped: no gradient
    const double x = scores[i];
    const int lo = std::clamp(static_cast<int>(std::floor(x * inv_width)), 0, M - 1);
    double g = 0.0;
    for (int m = lo; m <= std::min(lo + 1, M - 1); ++m) {
      const double offset = x - m / inv_width;
      if (std::abs(offset) * inv_width >= 1.0) continue;
      const double d_assign = offset >= 0.0 ? -inv_width : inv_width;
      g += (d_count[m] + (positive[i] ? d_count_positive[m] : 0.0)) * d_assign;
    }
    (*d_scores)[i] = g;
  }
  return ap;
}

double average_precision(const std::vector<double>& scores, const std::vector<std::uint8_t>& positive) {
  const int n = static_cast<int>(scores.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (scores[a] != scores[b]) return scores[a] > scores[b];
    return positive[a] < positive[b];  // ties: negatives first
  });
  double hits = 0.0, sum = 0.0;
  for (int r = 0; r < n; ++r) {
    if (!positive[order[r]]) continue;
    hits += 1.0;
    sum += hits / (r + 1);
  }
  return hits > 0.0 ? sum / hits : 0.0;
}

double expected_calibration_error(const std::vector<double>& probabilities, const std::vector<std::uint8_t>& positive,
                                  int bin_count) {
  const int n = static_cast<int>(probabilities.size());
  if (n == 0) return 0.0;
  std::vector<double> sum_p(bin_count, 0.0), sum_y(bin_count, 0.0), size(bin_count, 0.0);
  for (int i = 0; i < n; ++i) {
    const double p = std::clamp(probabilities[i], 0.0, 1.0);
    const int b = std::min(static_cast<int>(p * bin_count), bin_count - 1);
    sum_p[b] += p;
    sum_y[b] += positive[i] ? 1.0 : 0.0;
    size[b] += 1.0;
  }
  double ece = 0.0;
  for (int b = 0; b < bin_count; ++b)
    if (size[b] > 0.0) ece += std::abs(sum_p[b] - sum_y[b]) / n;
  return ece;
}

}  // namespace agdds::grasp_training
