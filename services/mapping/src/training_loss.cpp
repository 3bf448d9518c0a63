#include "agdds/mapping/training_loss.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace agdds::mapping {
namespace {

constexpr double kBceClamp = 1e-6;

bool finite_non_negative(double w) { return std::isfinite(w) && w >= 0.0; }

template <typename Scalar>
void check_channel(const std::vector<Scalar>& v, std::size_t expected, const char* name) {
  if (v.size() != expected)
    throw std::invalid_argument(std::string("TrainingLoss: rendered ") + name + " has " + std::to_string(v.size()) +
                                " values, expected " + std::to_string(expected));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(static_cast<double>(v[i])))
      throw std::invalid_argument(std::string("TrainingLoss: rendered ") + name + " value " + std::to_string(i) +
                                  " is not finite");
}

double sign(double d) { return d > 0.0 ? 1.0 : (d < 0.0 ? -1.0 : 0.0); }

}  // namespace

TrainingLoss::TrainingLoss(const LossWeights& weights, const SsimSettings& ssim, int thread_count)
    : weights_(weights), ssim_(ssim, std::max(1, thread_count)), pool_(std::max(1, thread_count)) {
  if (thread_count < 1)
    throw std::invalid_argument("TrainingLoss: thread_count must be >= 1, got " + std::to_string(thread_count));
  if (!finite_non_negative(weights.rgb_l1) || !finite_non_negative(weights.rgb_dssim) ||
      !finite_non_negative(weights.depth_l1) || !finite_non_negative(weights.target_bce))
    throw std::invalid_argument("TrainingLoss: every weight must be finite and >= 0");
}

template <>
std::vector<float>& TrainingLoss::dssim<float>() {
  return dssim_float_;
}
template <>
std::vector<double>& TrainingLoss::dssim<double>() {
  return dssim_double_;
}

template <typename Scalar>
LossTerms TrainingLoss::evaluate(const splat::RenderImagesT<Scalar>& rendered, const TrainingFrame& observed,
                                 splat::RenderImagesT<Scalar>& dL) {
  const std::string why = observed.validate();
  if (!why.empty()) throw std::invalid_argument("TrainingLoss: observed frame: " + why);
  const int w = observed.camera.width, h = observed.camera.height;
  if (rendered.width != w || rendered.height != h)
    throw std::invalid_argument("TrainingLoss: rendered is " + std::to_string(rendered.width) + " x " +
                                std::to_string(rendered.height) + ", observed " + std::to_string(w) + " x " +
                                std::to_string(h));
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  check_channel(rendered.rgb, 3 * n, "rgb");
  check_channel(rendered.depth_m, n, "depth_m");
  check_channel(rendered.target, n, "target");

  dL.width = w;
  dL.height = h;
  dL.rgb.resize(3 * n);
  dL.depth_m.resize(n);
  dL.target.resize(n);
  dL.alpha.clear();

  LossTerms t;
  std::vector<Scalar>& dssim_dx = dssim<Scalar>();
  dssim_dx.resize(3 * n);

  // SSIM, then the per-pixel terms (rgb needs SSIM's gradient), each with one contiguous block of
  // rows per thread: the passes are memory bound, and rows handed out one at a time made two
  // threads slower than one (each vertical blur read rows the other core had just written). Each row's sums are in double and added in row order below, so any
  // thread count gives the same bits. The depth gradient needs the number of valid pixels of the
  // whole image: rows store its sign, scaled once the count is known.
  const double inv_rgb = 1.0 / static_cast<double>(3 * n);
  const double inv_n = 1.0 / static_cast<double>(n);
  row_sums_.assign(static_cast<std::size_t>(h), RowSums{});
  t.ssim = ssim_.compute(rendered.rgb.data(), observed.rgb.data(), w, h, 3,
                         weights_.rgb_dssim > 0.0 ? dssim_dx.data() : nullptr);
  pool_.parallel_for_blocks(h, [&](int row_begin, int row_end) {
    for (int row = row_begin; row < row_end; ++row) {
      RowSums& rs = row_sums_[static_cast<std::size_t>(row)];
      const std::size_t i0 = static_cast<std::size_t>(row) * static_cast<std::size_t>(w), i1 = i0 + static_cast<std::size_t>(w);
      // RGB: L1 and SSIM's gradient.
      for (std::size_t i = 3 * i0; i < 3 * i1; ++i) {
        const double d = static_cast<double>(rendered.rgb[i]) - static_cast<double>(observed.rgb[i]);
        rs.rgb_l1 += std::abs(d);
        const double g_ssim = weights_.rgb_dssim > 0.0 ? -weights_.rgb_dssim * static_cast<double>(dssim_dx[i]) : 0.0;
        dL.rgb[i] = static_cast<Scalar>(weights_.rgb_l1 * inv_rgb * sign(d) + g_ssim);
      }
      for (std::size_t i = i0; i < i1; ++i) {
        // Depth: L1 over valid pixels.
        if (is_valid_depth(observed.depth_m[i])) {
          const double d = static_cast<double>(rendered.depth_m[i]) - static_cast<double>(observed.depth_m[i]);
          rs.depth_l1 += std::abs(d);
          ++rs.valid;
          dL.depth_m[i] = static_cast<Scalar>(sign(d));
        } else {
          dL.depth_m[i] = Scalar(0);
        }
        // Target: BCE against the mask (one log where the mask is exactly 0 or 1: same value).
        const double p_raw = static_cast<double>(rendered.target[i]);
        const double p = std::min(std::max(p_raw, kBceClamp), 1.0 - kBceClamp);
        const double m = static_cast<double>(observed.target_mask[i]);
        rs.bce -= m == 0.0 ? std::log(1.0 - p) : (m == 1.0 ? std::log(p) : m * std::log(p) + (1.0 - m) * std::log(1.0 - p));
        const bool clamped = p_raw < kBceClamp || p_raw > 1.0 - kBceClamp;
        dL.target[i] = clamped ? Scalar(0) : static_cast<Scalar>(weights_.target_bce * inv_n * (p - m) / (p * (1.0 - p)));
      }
    }
  });
  double l1 = 0.0, dl1 = 0.0, bce = 0.0;
  int valid = 0;
  for (const RowSums& rs : row_sums_) {
    l1 += rs.rgb_l1;
    dl1 += rs.depth_l1;
    bce += rs.bce;
    valid += rs.valid;
  }
  t.rgb_l1 = l1 * inv_rgb;
  t.valid_depth_pixels = valid;
  const double inv_valid = valid > 0 ? 1.0 / valid : 0.0;
  const Scalar depth_scale = static_cast<Scalar>(weights_.depth_l1 * inv_valid);
  for (std::size_t i = 0; i < n; ++i) dL.depth_m[i] *= depth_scale;
  t.depth_l1_m = dl1 * inv_valid;
  t.target_bce = bce * inv_n;

  t.total = weights_.rgb_l1 * t.rgb_l1 + weights_.rgb_dssim * (1.0 - t.ssim) + weights_.depth_l1 * t.depth_l1_m +
            weights_.target_bce * t.target_bce;
  return t;
}

template LossTerms TrainingLoss::evaluate<float>(const splat::RenderImagesT<float>&, const TrainingFrame&,
                                                 splat::RenderImagesT<float>&);
template LossTerms TrainingLoss::evaluate<double>(const splat::RenderImagesT<double>&, const TrainingFrame&,
                                                  splat::RenderImagesT<double>&);

}  // namespace agdds::mapping
