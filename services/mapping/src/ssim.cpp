#include "agdds/mapping/ssim.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace agdds::mapping {

Ssim::Ssim(const SsimSettings& settings) : settings_(settings) {
  if (settings.window_size_px < 1 || settings.window_size_px % 2 == 0)
    throw std::invalid_argument("Ssim: window_size_px must be odd and >= 1, got " +
                                std::to_string(settings.window_size_px));
  if (!(settings.sigma_px > 0.0) || !(settings.c1 > 0.0) || !(settings.c2 > 0.0))
    throw std::invalid_argument("Ssim: sigma_px, c1 and c2 must be > 0");
  const int half = settings.window_size_px / 2;
  window_.resize(static_cast<std::size_t>(settings.window_size_px));
  double sum = 0.0;
  for (int k = -half; k <= half; ++k) {
    const double w = std::exp(-0.5 * k * k / (settings.sigma_px * settings.sigma_px));
    window_[static_cast<std::size_t>(k + half)] = w;
    sum += w;
  }
  for (double& w : window_) w /= sum;
}

void Ssim::blur(const double* in, double* out) {
  const int w = width_, h = height_, half = settings_.window_size_px / 2;
  const double* g = window_.data() + half;  // g[k] for k in [-half, half]
  double* t = tmp_.data();
  // Horizontal pass: the interior columns with the full window (tap-outer loops, which vectorise),
  // then the border columns with the window cut at the image edge (zero padding).
  const int c_lo = std::min(half, w), c_hi = std::max(c_lo, w - half);
  for (int r = 0; r < h; ++r) {
    const double* __restrict row = in + static_cast<std::ptrdiff_t>(r) * w;
    double* __restrict trow = t + static_cast<std::ptrdiff_t>(r) * w;
    for (int c = c_lo; c < c_hi; ++c) trow[c] = 0.0;
    for (int k = -half; k <= half; ++k) {
      const double gk = g[k];
      const double* __restrict src = row + k;
      for (int c = c_lo; c < c_hi; ++c) trow[c] += gk * src[c];
    }
    for (int c = 0; c < w; ++c) {
      if (c == c_lo) c = c_hi;
      if (c >= w) break;
      const int k0 = c - half < 0 ? -c : -half;
      const int k1 = c + half >= w ? w - 1 - c : half;
      double s = 0.0;
      for (int k = k0; k <= k1; ++k) s += g[k] * row[c + k];
      trow[c] = s;
    }
  }
  for (int r = 0; r < h; ++r) {
    const int k0 = r - half < 0 ? -r : -half;
    const int k1 = r + half >= h ? h - 1 - r : half;
    double* __restrict orow = out + static_cast<std::ptrdiff_t>(r) * w;
    for (int c = 0; c < w; ++c) orow[c] = 0.0;
    for (int k = k0; k <= k1; ++k) {
      const double gk = g[k];
      const double* __restrict trow = t + static_cast<std::ptrdiff_t>(r + k) * w;
      for (int c = 0; c < w; ++c) orow[c] += gk * trow[c];
    }
  }
}

template <typename Scalar>
double Ssim::compute(const Scalar* x, const float* y, int width, int height, int channels, double* dssim_dx) {
  if (width < 1 || height < 1 || channels < 1)
    throw std::invalid_argument("Ssim::compute: width, height and channels must be >= 1, got " +
                                std::to_string(width) + " x " + std::to_string(height) + " x " +
                                std::to_string(channels));
  if (x == nullptr || y == nullptr) throw std::invalid_argument("Ssim::compute: null image");
  width_ = width;
  height_ = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (auto* v : {&tmp_, &x_, &y_, &xx_, &yy_, &xy_, &mu_x_, &mu_y_, &p_xx_, &p_yy_, &p_xy_}) v->resize(n);
  const double c1 = settings_.c1, c2 = settings_.c2;
  const double inv_count = 1.0 / (static_cast<double>(n) * channels);
  double ssim_sum = 0.0;
  for (int ch = 0; ch < channels; ++ch) {
    for (std::size_t i = 0; i < n; ++i) {
      const double xv = static_cast<double>(x[i * channels + ch]);
      const double yv = static_cast<double>(y[i * channels + ch]);
      x_[i] = xv;
      y_[i] = yv;
      xx_[i] = xv * xv;
      yy_[i] = yv * yv;
      xy_[i] = xv * yv;
    }
    blur(x_.data(), mu_x_.data());
    blur(y_.data(), mu_y_.data());
    blur(xx_.data(), p_xx_.data());
    blur(yy_.data(), p_yy_.data());
    blur(xy_.data(), p_xy_.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double mx = mu_x_[i], my = mu_y_[i];
      const double a1 = 2.0 * mx * my + c1;
      const double a2 = 2.0 * (p_xy_[i] - mx * my) + c2;
      const double b1 = mx * mx + my * my + c1;
      const double b2 = (p_xx_[i] - mx * mx) + (p_yy_[i] - my * my) + c2;
      const double s = a1 * a2 / (b1 * b2);
      ssim_sum += s;
      if (dssim_dx != nullptr) {
        // Per-pixel partials of S(mu_x, E[x^2], E[xy]) (mu_y, E[y^2] do not depend on x), scaled
        // by 1/count; reuse the product buffers, which are not needed any more for this channel.
        xx_[i] = inv_count * s * (2.0 * my / a1 - 2.0 * mx / b1 - 2.0 * my / a2 + 2.0 * mx / b2);  // dS/dmu_x
        yy_[i] = inv_count * (-s / b2);                                                             // dS/dE[x^2]
        xy_[i] = inv_count * (2.0 * s / a2);                                                        // dS/dE[xy]
      }
    }
    if (dssim_dx != nullptr) {
      // The zero-padded symmetric window is a symmetric linear operator, so its transpose is itself.
      blur(xx_.data(), mu_x_.data());
      blur(yy_.data(), p_xx_.data());
      blur(xy_.data(), p_xy_.data());
      for (std::size_t i = 0; i < n; ++i)
        dssim_dx[i * channels + ch] = mu_x_[i] + 2.0 * x_[i] * p_xx_[i] + y_[i] * p_xy_[i];
    }
  }
  return ssim_sum * inv_count;
}

template double Ssim::compute<float>(const float*, const float*, int, int, int, double*);
template double Ssim::compute<double>(const double*, const float*, int, int, int, double*);

}  // namespace agdds::mapping
