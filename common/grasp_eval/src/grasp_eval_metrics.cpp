#include "agdds/grasp_eval/grasp_eval_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace agdds::grasp_eval {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double roc_auc(const std::vector<double>& scores, const std::vector<bool>& positive) {
  if (scores.size() != positive.size()) throw std::invalid_argument("roc_auc: sizes differ");
  // Ranks with ties averaged; AUC = (sum of the positives' ranks - P (P + 1) / 2) / (P N).
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  double positive_rank_sum = 0.0;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && scores[order[j + 1]] == scores[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;  // 1-based mean rank of the tie group
    for (std::size_t k = i; k <= j; ++k)
      if (positive[order[k]]) positive_rank_sum += rank, ++positives;
    i = j + 1;
  }
  const std::size_t negatives = scores.size() - positives;
  if (positives == 0 || negatives == 0) return kNaN;
  const double p = static_cast<double>(positives);
  return (positive_rank_sum - 0.5 * p * (p + 1.0)) / (p * static_cast<double>(negatives));
}

double average_precision(const std::vector<double>& scores, const std::vector<bool>& positive) {
  if (scores.size() != positive.size()) throw std::invalid_argument("average_precision: sizes differ");
  const long positives = std::count(positive.begin(), positive.end(), true);
  if (positives == 0) return kNaN;
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  double ap = 0.0, previous_recall = 0.0;
  long true_positives = 0, taken = 0;
  for (std::size_t k = 0; k < order.size();) {
    const double threshold = scores[order[k]];
    for (; k < order.size() && scores[order[k]] == threshold; ++k, ++taken) true_positives += positive[order[k]];
    const double recall = static_cast<double>(true_positives) / positives;
    const double precision = static_cast<double>(true_positives) / taken;
    ap += (recall - previous_recall) * precision;
    previous_recall = recall;
  }
  return ap;
}

Calibration calibrate(const std::vector<double>& p_success, const std::vector<bool>& succeeded, int bin_count) {
  if (p_success.size() != succeeded.size()) throw std::invalid_argument("calibrate: sizes differ");
  if (bin_count < 1) throw std::invalid_argument("calibrate: bin_count must be >= 1");
  Calibration c;
  c.bins.resize(bin_count);
  std::vector<double> sum_p(bin_count, 0.0), sum_success(bin_count, 0.0);
  for (std::size_t i = 0; i < p_success.size(); ++i) {
    const double p = p_success[i];
    if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("calibrate: probability outside [0, 1]");
    const int b = std::min(static_cast<int>(std::floor(p * bin_count)), bin_count - 1);
    ++c.bins[b].count;
    sum_p[b] += p;
    sum_success[b] += succeeded[i] ? 1.0 : 0.0;
  }
  c.count = static_cast<int>(p_success.size());
  double ece = 0.0;
  for (int b = 0; b < bin_count; ++b) {
    CalibrationBin& bin = c.bins[b];
    if (bin.count == 0) continue;
    bin.mean_confidence = sum_p[b] / bin.count;
    bin.accuracy = sum_success[b] / bin.count;
    ece += static_cast<double>(bin.count) / c.count * std::abs(bin.accuracy - bin.mean_confidence);
  }
  c.expected_calibration_error = c.count == 0 ? kNaN : ece;
  return c;
}

namespace {
double rotation_angle_rad(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}
}  // namespace

double grasp_angle_deg(const geometry::Pose& a, const geometry::Pose& b) {
  const Eigen::Matrix3d relative = a.linear().transpose() * b.linear();
  const Eigen::Matrix3d half_turn_z = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  const double angle = std::min(rotation_angle_rad(relative), rotation_angle_rad(relative * half_turn_z));
  return angle * 180.0 / M_PI;
}

double grasp_translation_cm(const geometry::Pose& a, const geometry::Pose& b) {
  return 100.0 * (a.translation() - b.translation()).norm();
}

SetDistance mean_nearest_distance(const std::vector<geometry::Pose>& from, const std::vector<geometry::Pose>& to) {
  if (from.empty() || to.empty()) return {kNaN, kNaN};
  SetDistance d;
  for (const geometry::Pose& f : from) {
    double best_angle = std::numeric_limits<double>::infinity(), best_translation = best_angle;
    for (const geometry::Pose& t : to) {
      best_angle = std::min(best_angle, grasp_angle_deg(f, t));
      best_translation = std::min(best_translation, grasp_translation_cm(f, t));
    }
    d.angle_deg += best_angle;
    d.translation_cm += best_translation;
  }
  d.angle_deg /= from.size();
  d.translation_cm /= from.size();
  return d;
}

}  // namespace agdds::grasp_eval
