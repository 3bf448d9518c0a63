#include "probability_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace agdds::grasp_training {
namespace {

double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }
double sigmoid(double x) { return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }

double clamped_logit(double p) {
  const double c = std::min(std::max(p, 1e-9), 1.0 - 1e-9);
  return std::log(c) - std::log1p(-c);
}

// Mean negative log-likelihood of y under sigmoid(a u + b): softplus(v) - y v.
double log_loss(const std::vector<double>& u, const std::vector<bool>& y, double a, double b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double v = a * u[i] + b;
    sum += softplus(v) - (y[i] ? v : 0.0);
  }
  return sum / static_cast<double>(u.size());
}

}  // namespace

CalibrationFit fit_probability_calibration(const std::vector<double>& p_success, const std::vector<bool>& succeeded) {
  if (p_success.size() != succeeded.size()) throw std::invalid_argument("fit_probability_calibration: sizes differ");
  if (p_success.size() < 2) throw std::invalid_argument("fit_probability_calibration: fewer than 2 samples");
  const std::size_t positives = static_cast<std::size_t>(std::count(succeeded.begin(), succeeded.end(), true));
  if (positives == 0 || positives == succeeded.size())
    throw std::invalid_argument("fit_probability_calibration: every outcome is the same, the fit has no finite maximum");
  std::vector<double> u(p_success.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double p = p_success[i];
    if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("fit_probability_calibration: a p_S outside [0, 1]");
    u[i] = clamped_logit(p);
  }
  CalibrationFit fit;
  double a = 1.0, b = 0.0;
  fit.log_loss_before = log_loss(u, succeeded, a, b);
  double loss = fit.log_loss_before;
  for (fit.iterations = 0; fit.iterations < 100; ++fit.iterations) {
    // Gradient and Hessian of the mean loss in (a, b).
    double ga = 0, gb = 0, haa = 0, hab = 0, hbb = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      const double q = sigmoid(a * u[i] + b), r = q - (succeeded[i] ? 1.0 : 0.0), w = q * (1.0 - q);
      ga += r * u[i], gb += r;
      haa += w * u[i] * u[i], hab += w * u[i], hbb += w;
    }
    const double n = static_cast<double>(u.size());
    ga /= n, gb /= n, haa /= n, hab /= n, hbb /= n;
    if (std::abs(ga) + std::abs(gb) < 1e-12) break;
    // A tiny ridge keeps the step defined when every u is the same.
    haa += 1e-12, hbb += 1e-12;
    const double det = haa * hbb - hab * hab;
    double da = -(hbb * ga - hab * gb) / det, db = -(haa * gb - hab * ga) / det;
    if (!std::isfinite(da) || !std::isfinite(db)) da = -ga, db = -gb;
    double step = 1.0, next = log_loss(u, succeeded, a + da, b + db);
    while (!(next <= loss) && step > 1e-10) {
      step *= 0.5;
      next = log_loss(u, succeeded, a + step * da, b + step * db);
    }
    if (!(next <= loss)) break;
    const bool converged = loss - next < 1e-15;
    a += step * da, b += step * db, loss = next;
    if (converged) break;
  }
  if (!(a > 0.0))
    throw std::runtime_error("fit_probability_calibration: the fitted scale is " + std::to_string(a) +
                             ": p_S ranks these outcomes backwards, no order-keeping calibration fits");
  fit.calibration.scale = a;
  fit.calibration.bias = b;
  fit.log_loss_after = loss;
  return fit;
}

double apply_calibration(const inference::ProbabilityCalibration& calibration, double p) {
  return sigmoid(calibration.scale * clamped_logit(p) + calibration.bias);
}

}  // namespace agdds::grasp_training
