#include "agdds/inference/grasp_probability_head.hpp"

#include <algorithm>
#include <cmath>

namespace agdds::inference {
namespace {
// log(e^a + e^b + 2) and its partials (the softmax weights of a and b).
struct LogPartition {
  double value, weight_a, weight_b;
};
LogPartition log_partition(double a, double b) {
  const double m = std::max({a, b, std::log(2.0)});
  const double ea = std::exp(a - m), eb = std::exp(b - m), e2 = 2.0 * std::exp(-m);
  const double s = ea + eb + e2;
  return {m + std::log(s), ea / s, eb / s};
}
double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }
double sigmoid(double x) { return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }
}  // namespace

const char* to_string(ProbabilityHead head) {
  return head == ProbabilityHead::kUnnormalized ? "unnormalized" : "normalized";
}

double binary_entropy(double p) {
  double h = 0.0;
  if (p > 0.0) h -= p * std::log(p);
  if (p < 1.0) h -= (1.0 - p) * std::log1p(-p);
  return h;
}

double binary_entropy_derivative(double p) { return std::log1p(-p) - std::log(p); }

std::string ProbabilityCalibration::problem() const {
  if (!(scale > 0.0) || !std::isfinite(scale)) return "calibration scale must be finite and > 0";
  if (!std::isfinite(bias)) return "calibration bias must be finite";
  return "";
}

GraspHeadOutput evaluate_head(double a_s, double a_f, double log_temperature, ProbabilityHead head,
                              const ProbabilityCalibration& calibration) {
  GraspHeadOutput o;
  const LogPartition z = log_partition(a_s, a_f);
  if (head == ProbabilityHead::kUnnormalized) {
    o.log_p_success = a_s - z.value;
    o.log_p_failure = a_f - z.value;
    o.d_log_p_success_d_a[0] = 1.0 - z.weight_a;
    o.d_log_p_success_d_a[1] = -z.weight_b;
    o.d_log_p_failure_d_a[0] = -z.weight_a;
    o.d_log_p_failure_d_a[1] = 1.0 - z.weight_b;
  } else {
    o.log_p_success = softplus(a_s) - z.value;
    o.log_p_failure = softplus(a_f) - z.value;
    o.d_log_p_success_d_a[0] = sigmoid(a_s) - z.weight_a;
    o.d_log_p_success_d_a[1] = -z.weight_b;
    o.d_log_p_failure_d_a[0] = -z.weight_a;
    o.d_log_p_failure_d_a[1] = sigmoid(a_f) - z.weight_b;
  }
  o.p_success = std::exp(o.log_p_success);
  o.p_failure = std::exp(o.log_p_failure);
  const double temperature = std::exp(log_temperature);
  o.energy_success = -temperature * o.log_p_success;
  o.energy_failure = -temperature * o.log_p_failure;
  o.d_energy_success_d_log_temperature = o.energy_success;
  o.d_energy_failure_d_log_temperature = o.energy_failure;
  for (int k = 0; k < 2; ++k) {
    o.d_energy_success_d_a[k] = -temperature * o.d_log_p_success_d_a[k];
    o.d_energy_failure_d_a[k] = -temperature * o.d_log_p_failure_d_a[k];
  }
  if (calibration.identity()) {
    o.entropy = binary_entropy(o.p_success);
    const double dh_dp = binary_entropy_derivative(o.p_success);
    for (int k = 0; k < 2; ++k) {
      o.d_p_success_d_a[k] = o.p_success * o.d_log_p_success_d_a[k];
      o.d_entropy_d_a[k] = dh_dp * o.d_p_success_d_a[k];
    }
    return o;
  }
  // logit p_S = log p_S - log(1 - p_S), in log space: 1 - p_S = (e^{a_F} + 2) / Z (unnormalized)
  // or (e^{a_F} + 1) / Z (normalized), so no cancellation near p_S = 1.
  const bool unnormalized = head == ProbabilityHead::kUnnormalized;
  const double shift = unnormalized ? std::log(2.0) : 0.0;
  const double log_one_minus_p = softplus(a_f - shift) + shift - z.value;
  const double u = o.log_p_success - log_one_minus_p;
  const double d_u_d_a[2] = {o.d_log_p_success_d_a[0] + z.weight_a,
                             o.d_log_p_success_d_a[1] - (sigmoid(a_f - shift) - z.weight_b)};
  const double v = calibration.scale * u + calibration.bias;
  o.p_success = sigmoid(v);
  o.entropy = binary_entropy(o.p_success);
  const double dp_dv = sigmoid(v) * sigmoid(-v);
  for (int k = 0; k < 2; ++k) {
    o.d_p_success_d_a[k] = dp_dv * calibration.scale * d_u_d_a[k];
    o.d_entropy_d_a[k] = -v * o.d_p_success_d_a[k];  // dh/dp = log((1 - p) / p) = -v
  }
  return o;
}

}  // namespace agdds::inference
