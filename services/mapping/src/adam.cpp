#include "agdds/mapping/adam.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace agdds::mapping {
namespace {

bool lr_ok(double lr) { return std::isfinite(lr) && lr >= 0.0; }

void resize_zero(GaussianAdam::Moments& s, std::size_t values) {
  s.m.assign(values, 0.0f);
  s.v.assign(values, 0.0f);
}

// One Adam update of `count` parameters stored contiguously; their moments start at `offset`.
void update(float* p, const float* g, GaussianAdam::Moments& s, std::size_t offset, std::size_t count, double lr,
            double b1, double b2, double step_size_scale, double inv_sqrt_bc2, double eps) {
  const double step_size = lr * step_size_scale;
  float* __restrict sm = s.m.data() + offset;
  float* __restrict sv = s.v.data() + offset;
  for (std::size_t i = 0; i < count; ++i) {
    const double gi = static_cast<double>(g[i]);
    const double m = b1 * sm[i] + (1.0 - b1) * gi;
    const double v = b2 * sv[i] + (1.0 - b2) * gi * gi;
    sm[i] = static_cast<float>(m);
    sv[i] = static_cast<float>(v);
    p[i] = static_cast<float>(p[i] - step_size * m / (std::sqrt(v) * inv_sqrt_bc2 + eps));
  }
}

void remap(GaussianAdam::Moments& s, const std::vector<int>& source_row, int width) {
  GaussianAdam::Moments out;
  resize_zero(out, source_row.size() * static_cast<std::size_t>(width));
  for (std::size_t r = 0; r < source_row.size(); ++r) {
    if (source_row[r] < 0) continue;
    for (int k = 0; k < width; ++k) {
      out.m[r * width + k] = s.m[static_cast<std::size_t>(source_row[r]) * width + k];
      out.v[r * width + k] = s.v[static_cast<std::size_t>(source_row[r]) * width + k];
    }
  }
  s = std::move(out);
}

}  // namespace

std::string AdamSettings::validate() const {
  if (!(std::isfinite(scene_extent_m) && scene_extent_m > 0.0)) return "scene_extent_m must be finite and > 0";
  if (!lr_ok(means_lr_per_extent) || !lr_ok(log_scales_lr) || !lr_ok(opacity_logits_lr) || !lr_ok(colors_lr) ||
      !lr_ok(target_logits_lr))
    return "every learning rate must be finite and >= 0";
  if (!(means_final_fraction > 0.0 && means_final_fraction <= 1.0)) return "means_final_fraction must be in (0, 1]";
  if (means_decay_steps < 1) return "means_decay_steps must be >= 1";
  if (!(beta1 >= 0.0 && beta1 < 1.0) || !(beta2 >= 0.0 && beta2 < 1.0)) return "beta1 and beta2 must be in [0, 1)";
  if (!(std::isfinite(eps) && eps > 0.0)) return "eps must be finite and > 0";
  return {};
}

double means_learning_rate(const AdamSettings& s, int step) {
  const double lr0 = s.means_lr_per_extent * s.scene_extent_m;
  if (lr0 == 0.0) return 0.0;
  const double lr1 = lr0 * s.means_final_fraction;
  const double clamped = step < 0 ? 0.0 : (step > s.means_decay_steps ? s.means_decay_steps : step);
  const double f = clamped / s.means_decay_steps;
  return std::exp((1.0 - f) * std::log(lr0) + f * std::log(lr1));
}

GaussianAdam::GaussianAdam(const AdamSettings& settings, int gaussian_count, int thread_count) : settings_(settings) {
  const std::string why = settings.validate();
  if (!why.empty()) throw std::invalid_argument("GaussianAdam: " + why);
  if (gaussian_count < 0) throw std::invalid_argument("GaussianAdam: gaussian_count must be >= 0");
  if (thread_count < 1) throw std::invalid_argument("GaussianAdam: thread_count must be >= 1");
  pool_ = std::make_unique<splat::ThreadPool>(thread_count);
  const std::size_t n = static_cast<std::size_t>(gaussian_count);
  resize_zero(means_, 3 * n);
  resize_zero(log_scales_, n);
  resize_zero(opacity_logits_, n);
  resize_zero(colors_, 3 * n);
  resize_zero(target_logits_, n);
}

void GaussianAdam::step(splat::GaussianMap& map, const splat::GaussianGradient& grad) {
  // Sizes of every member (a full map.validate() would also scan every value for finiteness,
  // about a tenth of the step's cost; the gradient is scanned, the map is the caller's).
  auto rows_ok = [&](const auto& x) {
    return x.means.rows() == size() && x.log_scales.size() == size() && x.opacity_logits.size() == size() &&
           x.colors.rows() == size() && x.target_logits.size() == size();
  };
  if (!rows_ok(map) || !rows_ok(grad))
    throw std::invalid_argument("GaussianAdam::step: map has " + std::to_string(map.size()) + " Gaussians, gradient " +
                                std::to_string(grad.size()) + ", optimiser state " + std::to_string(size()) +
                                " (in every member; call remap_rows after densification)");
  const std::string grad_why = grad.validate();  // also checks finiteness
  if (!grad_why.empty()) throw std::invalid_argument("GaussianAdam::step: gradient: " + grad_why);
  const double b1 = settings_.beta1, b2 = settings_.beta2;
  const double t = static_cast<double>(step_count_ + 1);
  const double scale = 1.0 / (1.0 - std::pow(b1, t));
  const double inv_sqrt_bc2 = 1.0 / std::sqrt(1.0 - std::pow(b2, t));
  const std::size_t n = static_cast<std::size_t>(size());
  const double eps = settings_.eps;
  struct Group {
    float* p;
    const float* g;
    Moments* s;
    std::size_t count;
    double lr;
  };
  const Group groups[5] = {{map.means.data(), grad.means.data(), &means_, 3 * n, next_means_learning_rate()},
                           {map.log_scales.data(), grad.log_scales.data(), &log_scales_, n, settings_.log_scales_lr},
                           {map.opacity_logits.data(), grad.opacity_logits.data(), &opacity_logits_, n,
                            settings_.opacity_logits_lr},
                           {map.colors.data(), grad.colors.data(), &colors_, 3 * n, settings_.colors_lr},
                           {map.target_logits.data(), grad.target_logits.data(), &target_logits_, n,
                            settings_.target_logits_lr}};
  // Each group in `parts` contiguous slices, one task each; element-wise, so any split gives the same bits.
  const int parts = pool_->thread_count();
  pool_->parallel_for(5 * parts, [&](int task, int) {
    const Group& gr = groups[task / parts];
    const std::size_t begin = gr.count * static_cast<std::size_t>(task % parts) / parts;
    const std::size_t end = gr.count * static_cast<std::size_t>(task % parts + 1) / parts;
    update(gr.p + begin, gr.g + begin, *gr.s, begin, end - begin, gr.lr, b1, b2, scale, inv_sqrt_bc2, eps);
  });
  ++step_count_;
}

void GaussianAdam::zero_opacity_moments() {
  std::fill(opacity_logits_.m.begin(), opacity_logits_.m.end(), 0.0f);
  std::fill(opacity_logits_.v.begin(), opacity_logits_.v.end(), 0.0f);
}

void GaussianAdam::remap_rows(const std::vector<int>& source_row) {
  const int old = size();
  for (std::size_t r = 0; r < source_row.size(); ++r)
    if (source_row[r] < -1 || source_row[r] >= old)
      throw std::invalid_argument("GaussianAdam::remap_rows: entry " + std::to_string(r) + " is " +
                                  std::to_string(source_row[r]) + ", not -1 or a row of the " + std::to_string(old) +
                                  " old ones");
  remap(means_, source_row, 3);
  remap(log_scales_, source_row, 1);
  remap(opacity_logits_, source_row, 1);
  remap(colors_, source_row, 3);
  remap(target_logits_, source_row, 1);
}

}  // namespace agdds::mapping
